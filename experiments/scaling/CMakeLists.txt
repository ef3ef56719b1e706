# Issue 14: the model of data-parallel efficiency on N nodes (measure.sh measures the input).
zdepth_add_experiment(scaling_model model_main.cpp)
target_include_directories(scaling_model PRIVATE ${PROJECT_SOURCE_DIR})
