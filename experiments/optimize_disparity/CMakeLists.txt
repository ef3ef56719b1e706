zdepth_add_experiment(optimize_disparity main.cpp baselines.cpp report.cpp)
