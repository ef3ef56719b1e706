# The study (issues 13 and 25): reference predictions beside the trained networks', and the
# report. The report's tables and statistics are a library of their own, tested in tests/.
add_library(zdepth_study STATIC markdown_table.cpp paired_bootstrap.cpp seed_statistics.cpp study_files.cpp)
target_include_directories(zdepth_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zdepth_study PUBLIC zdepth_core)

zdepth_add_experiment(study_references references_main.cpp)
target_link_libraries(study_references PRIVATE zdepth_study)
zdepth_add_experiment(study_report report_main.cpp)
target_link_libraries(study_report PRIVATE zdepth_study)
zdepth_add_experiment(narrow_foreground narrow_foreground_main.cpp)
target_link_libraries(narrow_foreground PRIVATE zdepth_study)
zdepth_add_experiment(local_descent local_descent_main.cpp)
target_link_libraries(local_descent PRIVATE zdepth_study)
zdepth_add_experiment(depth_hints depth_hints_main.cpp)
zdepth_add_experiment(compare_runs compare_runs_main.cpp)
zdepth_add_experiment(hint_coverage hint_coverage_main.cpp)
target_link_libraries(compare_runs PRIVATE zdepth_study)

# Bad input is a clear error and a non-zero exit (the loss_landscape CLI test driver).
if(ZDEPTH_BUILD_TESTS)
  enable_testing()
  set(cli_test ${PROJECT_SOURCE_DIR}/experiments/loss_landscape/cli_test.sh)
  set(test_list ${PROJECT_SOURCE_DIR}/results/study/lists/test_files.txt)
  # study_cli_fails(PROGRAM SUITE NAME PATTERN [flags]): PROGRAM exits non-zero printing PATTERN.
  function(study_cli_fails program suite name pattern)
    add_test(NAME ${suite}.${name}
             COMMAND bash ${cli_test} fails $<TARGET_FILE:${program}> "${pattern}"
                     --out ${CMAKE_CURRENT_BINARY_DIR}/${program}_cli_out ${ARGN})
  endfunction()
  function(narrow_foreground_cli_fails name pattern)
    study_cli_fails(narrow_foreground NarrowForegroundCli ${name} "${pattern}" ${ARGN})
  endfunction()
  study_cli_fails(depth_hints DepthHintsCli NoFlags "need --data_path, --filenames_file and --out or --left_out")
  study_cli_fails(depth_hints DepthHintsCli BadSource "--source must be 'optimizer' or 'gt', not 'sgm'"
                  --data_path /nonexistent --filenames_file ${test_list} --source sgm)
  study_cli_fails(depth_hints DepthHintsCli MissingList "file list '/nonexistent.txt'"
                  --data_path /nonexistent --filenames_file /nonexistent.txt)
  study_cli_fails(compare_runs CompareRunsCli NoFlags "need --a, --b and --out")
  study_cli_fails(compare_runs CompareRunsCli BadMetric "--metrics: 'eigen80' is not protocol:column"
                  --a d:a --b d:b --metrics eigen80)
  study_cli_fails(hint_coverage HintCoverageCli NoFlags "need --data_path, --filenames_file, --hints")
  narrow_foreground_cli_fails(NoFlags "need --gt_path, --filenames_file, --runs and --out")
  narrow_foreground_cli_fails(EigenSplit "--split eigen has sparse GT"
                              --split eigen --gt_path /nonexistent --filenames_file ${test_list} --runs a)
  narrow_foreground_cli_fails(MissingList "file list '/nonexistent.txt': no such file"
                              --gt_path /nonexistent --filenames_file /nonexistent.txt --runs a)
  narrow_foreground_cli_fails(MissingRun "run 'nosuchrun': no '/nonexistent/nosuchrun/test/disparities.npy'"
                              --gt_path /nonexistent --filenames_file ${test_list} --predictions_dir /nonexistent
                              --runs nosuchrun)
  narrow_foreground_cli_fails(NoRun "--runs names no run" --gt_path /nonexistent --filenames_file ${test_list} --runs ,)
  narrow_foreground_cli_fails(NameWithoutFolder "run 'a' is a name, but no --predictions_dir holds it"
                              --gt_path /nonexistent --filenames_file ${test_list} --runs a)
  function(local_descent_cli_fails name pattern)
    study_cli_fails(local_descent LocalDescentCli ${name} "${pattern}" ${ARGN})
  endfunction()
  set(kitti_list ${PROJECT_SOURCE_DIR}/results/study/lists/kitti2015_files.txt)
  set(zncc_kitti ${PROJECT_SOURCE_DIR}/results/study/predictions/zncc_s1/kitti2015/disparities.npy)
  local_descent_cli_fails(NoFlags "need --gt_path, --filenames_file, --predictions and --out")
  local_descent_cli_fails(EigenSplit "--split eigen has sparse GT"
                          --split eigen --gt_path /nonexistent --filenames_file ${kitti_list} --predictions x.npy)
  local_descent_cli_fails(BadHeight "--height 0 or >= 16"
                          --gt_path /nonexistent --filenames_file ${kitti_list} --predictions x.npy --height 8)
  local_descent_cli_fails(MissingPredictions "predictions '/nonexistent.npy': no such file"
                          --gt_path /nonexistent --filenames_file ${kitti_list} --predictions /nonexistent.npy)
  # The KITTI 2015 stack (20 frames) against the one-frame list of the dense split.
  local_descent_cli_fails(CountMismatch "has 20 images, the list 1" --split dense --gt_path /nonexistent
                          --filenames_file ${PROJECT_SOURCE_DIR}/results/study/overfit_one_frame/frame_once.txt
                          --predictions ${zncc_kitti})
endif()
