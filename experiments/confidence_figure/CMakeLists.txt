# The study's confidence figure (the paper's Fig. "Confidence estimation results") from two predict runs.
zdepth_add_experiment(confidence_figure main.cpp)
