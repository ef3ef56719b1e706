# The paper working end to end (issue 26): run.sh's one-page summary.
zdepth_add_experiment(quick_summary summary_main.cpp)
target_link_libraries(quick_summary PRIVATE zdepth_study)
