# Middlebury-style metrics of one disparity map against its GT (issue 12), through the
# evaluator of src/eval/disparity_metrics.h.
zdepth_add_experiment(evaluate_disparity main.cpp)

# Command-line tests on the maps of the evaluate_kitti fixture world
# (tests/eval_kitti_fixture.h; experiments/evaluate_kitti/CMakeLists.txt writes it).
if(ZDEPTH_BUILD_TESTS)
  enable_testing()
  set(cli_test ${PROJECT_SOURCE_DIR}/experiments/loss_landscape/cli_test.sh)
  set(world ${CMAKE_BINARY_DIR}/experiment_targets/evaluate_kitti/cli_world)
  set(png16 ${world}/kitti2015/training/disp_noc_0/000000_10.png)
  function(evaluate_disparity_cli_fails name pattern)
    add_test(NAME EvaluateDisparityCli.${name}
             COMMAND bash ${cli_test} fails $<TARGET_FILE:evaluate_disparity> "${pattern}" ${ARGN})
    set_tests_properties(EvaluateDisparityCli.${name} PROPERTIES FIXTURES_REQUIRED evaluate_kitti_world)
  endfunction()
  evaluate_disparity_cli_fails(NoInput "give --pred and --gt")
  evaluate_disparity_cli_fails(MissingEstimate "PFM '/nonexistent.pfm': no such file"
                               --pred /nonexistent.pfm --gt ${world}/disp_wall.pfm)
  evaluate_disparity_cli_fails(UnknownExtension "estimate '.*disparities.txt': unknown extension '.txt'"
                               --pred ${world}/disparities.txt --gt ${world}/disp_wall.pfm)
  evaluate_disparity_cli_fails(StackOfThree "estimate '.*disparities.npy': holds 3 maps"
                               --pred ${world}/disparities.npy --gt ${world}/disp_wall.pfm)
  evaluate_disparity_cli_fails(SizeMismatch "estimate '.*disp_wall.pfm': size 64x24 differs from the ground truth's 32x12"
                               --pred ${world}/disp_wall.pfm --gt ${world}/half.png)
  evaluate_disparity_cli_fails(NoKnownGt "ground truth '.*zero.png': no pixel has a known disparity"
                               --pred ${world}/disp_wall.pfm --gt ${world}/zero.png)
  evaluate_disparity_cli_fails(BadUnit "--pred_unit must be 'px' or 'width', not 'km'"
                               --pred ${world}/disp_wall.pfm --gt ${png16} --pred_unit km)
  add_test(NAME EvaluateDisparityCli.PfmAgainstKittiPng
           COMMAND bash ${cli_test} writes $<TARGET_FILE:evaluate_disparity> ${CMAKE_CURRENT_BINARY_DIR}/pfm_png metrics.json
                   --pred ${world}/disp_wall_4px.pfm --gt ${png16})
  add_test(NAME EvaluateDisparityCli.NpyAgainstPfm
           COMMAND bash ${cli_test} writes $<TARGET_FILE:evaluate_disparity> ${CMAKE_CURRENT_BINARY_DIR}/npy_pfm metrics.json
                   --pred ${world}/disp_wall.npy --gt ${world}/disp_wall.pfm)
  set_tests_properties(EvaluateDisparityCli.PfmAgainstKittiPng EvaluateDisparityCli.NpyAgainstPfm
                       PROPERTIES FIXTURES_REQUIRED evaluate_kitti_world)
endif()
