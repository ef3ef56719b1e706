# bf16 against fp32 training (issue 28, item 4): the comparison of the evaluations.
zdepth_add_experiment(bf16_compare compare_main.cpp)
target_link_libraries(bf16_compare PRIVATE zdepth_study)
