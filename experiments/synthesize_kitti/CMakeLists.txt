# The synthetic KITTI world (issue 10); the world itself lives in src/world/ (zdepth_core)
# so that the tests generate worlds in-process.
zdepth_add_experiment(synthesize_kitti main.cpp progress_meter.cpp frames_figure.cpp)

# Command-line tests with loss_landscape's runner: bad input fails with a message naming
# the problem; a tiny world is written. They write only below this build folder.
if(ZDEPTH_BUILD_TESTS)
  enable_testing()
  set(cli_test ${PROJECT_SOURCE_DIR}/experiments/loss_landscape/cli_test.sh)
  set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  function(synthesize_kitti_cli_fails name pattern)
    add_test(NAME SynthesizeKittiCli.${name}
             COMMAND bash ${cli_test} fails $<TARGET_FILE:synthesize_kitti> "${pattern}" --out ${cli_out} ${ARGN})
  endfunction()
  synthesize_kitti_cli_fails(BadFormat "--format must be jpg or png, not 'gif'" --format gif)
  synthesize_kitti_cli_fails(OneDrive "--drives must be >= 2" --drives 1)
  synthesize_kitti_cli_fails(AllDrivesTest "--test_drives must be in \\[1, drives - 1\\]" --drives 3 --test_drives 3)
  synthesize_kitti_cli_fails(BadVelodyne "--velodyne must be test or all, not 'some'" --velodyne some)
  synthesize_kitti_cli_fails(TinyImage "--width and --height must be in \\[16, 8192\\]" --width 8)
  synthesize_kitti_cli_fails(MissingTextures "textures: /nonexistent is not a directory" --textures /nonexistent)
  synthesize_kitti_cli_fails(FigureWithoutWorld "/nonexistent/eigen_test_files.txt" --out /nonexistent --figure ${cli_out}/f.png)
  synthesize_kitti_cli_fails(StrayArgument "unexpected argument 'extra'" extra)
  add_test(NAME SynthesizeKittiCli.TinyWorldWritesItsReadme
           COMMAND bash ${cli_test} writes $<TARGET_FILE:synthesize_kitti> ${cli_out}/tiny README.md
                   --drives 2 --test_drives 1 --frames 1 --width 64 --height 32)
endif()
