zdepth_add_experiment(synthesize_kitti main.cpp progress_meter.cpp frames_figure.cpp)
