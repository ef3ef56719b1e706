# The study (issues 13 and 25): reference predictions beside the trained networks', and the
# report. The report's tables and statistics are a library of their own, tested in tests/.
add_library(zdepth_study STATIC markdown_table.cpp paired_bootstrap.cpp seed_statistics.cpp study_files.cpp)
target_include_directories(zdepth_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zdepth_study PUBLIC zdepth_core)

zdepth_add_experiment(study_references references_main.cpp)
target_include_directories(study_references PRIVATE ${PROJECT_SOURCE_DIR})
zdepth_add_experiment(study_report report_main.cpp)
target_link_libraries(study_report PRIVATE zdepth_study)
zdepth_add_experiment(narrow_foreground narrow_foreground_main.cpp)
target_include_directories(narrow_foreground PRIVATE ${PROJECT_SOURCE_DIR})
