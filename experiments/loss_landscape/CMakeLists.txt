# Loss landscape of L1 vs ZNCC (issue 3); the reusable logic lives in src/landscape/
# (zdepth_core) so the tests link it.
zdepth_add_experiment(loss_landscape
  main.cpp
  curve_report.cpp
  representative.cpp
  stats_report.cpp)
target_include_directories(loss_landscape PRIVATE ${PROJECT_SOURCE_DIR})
