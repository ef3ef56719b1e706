# The study (issue 13): reference predictions beside the trained networks'.
zdepth_add_experiment(study_references references_main.cpp)
target_include_directories(study_references PRIVATE ${PROJECT_SOURCE_DIR})
zdepth_add_experiment(study_report report_main.cpp)
target_include_directories(study_report PRIVATE ${PROJECT_SOURCE_DIR})
