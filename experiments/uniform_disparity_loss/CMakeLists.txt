# The training losses of uniform disparity fields and of the GT field (the start of training).
zdepth_add_experiment(uniform_disparity_loss main.cpp)
target_include_directories(uniform_disparity_loss PRIVATE ${PROJECT_SOURCE_DIR})

# Bad input is a clear error and a non-zero exit (the loss_landscape CLI test driver).
if(ZDEPTH_BUILD_TESTS)
  enable_testing()
  set(cli_test ${PROJECT_SOURCE_DIR}/experiments/loss_landscape/cli_test.sh)
  function(uniform_disparity_loss_cli_fails name pattern)
    add_test(NAME UniformDisparityLossCli.${name}
             COMMAND bash ${cli_test} fails $<TARGET_FILE:uniform_disparity_loss> "${pattern}"
                     --out ${CMAKE_CURRENT_BINARY_DIR}/cli_out ${ARGN})
  endfunction()
  uniform_disparity_loss_cli_fails(NoFolder "give --kitti2015_dir")
  uniform_disparity_loss_cli_fails(MissingFolder "'/nonexistent/training/disp_noc_0': no such directory"
                                   --kitti2015_dir /nonexistent)
  uniform_disparity_loss_cli_fails(BadSize "must be multiples of 8" --kitti2015_dir /nonexistent --input_width 100)
  uniform_disparity_loss_cli_fails(InitOutsideTheSweep "--init must be in" --kitti2015_dir /nonexistent --init 0.5)
endif()
