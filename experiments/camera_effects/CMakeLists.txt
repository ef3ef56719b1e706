# What each real-camera effect of the world does to a GT-aligned pair (issue 25).
zdepth_add_experiment(camera_effects main.cpp)
target_include_directories(camera_effects PRIVATE ${PROJECT_SOURCE_DIR})

# Bad input is a clear error and a non-zero exit (the loss_landscape CLI test driver).
if(ZDEPTH_BUILD_TESTS)
  enable_testing()
  set(cli_test ${PROJECT_SOURCE_DIR}/experiments/loss_landscape/cli_test.sh)
  function(camera_effects_cli_fails name pattern)
    add_test(NAME CameraEffectsCli.${name}
             COMMAND bash ${cli_test} fails $<TARGET_FILE:camera_effects> "${pattern}"
                     --out ${CMAKE_CURRENT_BINARY_DIR}/cli_out ${ARGN})
  endfunction()
  camera_effects_cli_fails(NoWorlds "give --worlds")
  camera_effects_cli_fails(NotNameFolder "'nofolder' is not name=folder" --worlds nofolder)
  camera_effects_cli_fails(MissingWorld "no such directory" --worlds a=/nonexistent)
  camera_effects_cli_fails(BadStride "--stride must be >= 1" --worlds a=/x --stride 0)
endif()

if(ZDEPTH_BUILD_TESTS)
  add_test(NAME CameraEffectsWorld.VignettingRaisesL1AndNotZncc
           COMMAND bash ${PROJECT_SOURCE_DIR}/experiments/camera_effects/world_test.sh
                   $<TARGET_FILE:synthesize_kitti> $<TARGET_FILE:camera_effects> ${CMAKE_CURRENT_BINARY_DIR}/world_test)
endif()
