# Loss landscape of L1 vs ZNCC (issue 3); the reusable logic lives in src/landscape/
# (zdepth_core) so the tests link it.
zdepth_add_experiment(loss_landscape
  main.cpp
  curve_report.cpp
  representative.cpp
  stats_report.cpp)
target_include_directories(loss_landscape PRIVATE ${PROJECT_SOURCE_DIR})

# Command-line tests: bad input must fail with a message naming the problem. They run
# from the repository root (the default paths are relative to it) and write only below
# this build folder.
if(ZDEPTH_BUILD_TESTS)
  # The top level enables testing after adding the experiments; enable it here too so
  # these tests are registered.
  enable_testing()
  set(cli_test ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
  set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  function(loss_landscape_cli_fails name pattern)
    add_test(NAME LossLandscapeCli.${name}
             COMMAND bash ${cli_test} fails $<TARGET_FILE:loss_landscape> "${pattern}" --out ${cli_out} ${ARGN})
    set_tests_properties(LossLandscapeCli.${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endfunction()
  loss_landscape_cli_fails(PixelOutsideTheImage "pixel \\(700, 10\\) is outside the 641x555 image" --x 700 --y 10)
  loss_landscape_cli_fails(EmptyRange "empty disparity range \\[50, 40\\]" --x 10 --y 10 --d_min 50 --d_max 40)
  loss_landscape_cli_fails(StatsWithoutGt "--stats needs ground truth" --stats --gt=)
  loss_landscape_cli_fails(NoMode "nothing to do")
  loss_landscape_cli_fails(BothModes "choose one mode" --stats --x 3 --y 4)
  loss_landscape_cli_fails(OnlyX "needs both --x and --y" --x 3)
  loss_landscape_cli_fails(TooFewPixels "--pixels 2 must be at least 3" --stats --pixels 2)
  loss_landscape_cli_fails(EvenWindow "--texture_window 4 must be odd" --stats --texture_window 4)
  loss_landscape_cli_fails(BadScale "scale 0 must be in \\(0, 1\\]" --x 1 --y 1 --scale 0)
  loss_landscape_cli_fails(MissingImage "left image '/nonexistent.png': no such file" --x 1 --y 1 --left /nonexistent.png)
  loss_landscape_cli_fails(UnknownFlag "unknown command line flag 'bogus'" --bogus 1)
  loss_landscape_cli_fails(NotANumber "illegal value 'ten' specified for int32 flag 'x'" --x ten --y 1)
  loss_landscape_cli_fails(StrayArgument "unexpected argument 'extra'" --x 1 --y 1 extra)
  loss_landscape_cli_fails(KittiWithoutStats "--kitti2015_dir needs --stats" --kitti2015_dir /nonexistent)
  loss_landscape_cli_fails(KittiAndLeft "--kitti2015_dir replaces --left" --stats --kitti2015_dir /nonexistent
                           --left /nonexistent.png)
  loss_landscape_cli_fails(PairsWithoutKitti "--pairs needs --kitti2015_dir" --stats --pairs 3)
  loss_landscape_cli_fails(KittiMissingFolder "ground truth folder '/nonexistent/training/disp_noc_0': no such directory"
                           --stats --kitti2015_dir /nonexistent)
  add_test(NAME LossLandscapeCli.CurveModeWritesCsvAndPlot
           COMMAND bash ${cli_test} writes $<TARGET_FILE:loss_landscape> ${cli_out}/curve curve_100_80.png
                   --x 100 --y 80 --scale 0.25)
  set_tests_properties(LossLandscapeCli.CurveModeWritesCsvAndPlot PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
