# Evaluation with the field's protocols (issue 12); the protocol code lives in src/eval/
# (zdepth_core) so the tests link it.
zdepth_add_experiment(evaluate_kitti main.cpp sparsification_plot.cpp)
target_include_directories(evaluate_kitti PRIVATE ${PROJECT_SOURCE_DIR})
# GT-derived stand-in predictions (not a network's) for exercising the evaluation.
zdepth_add_experiment(evaluate_kitti_gt_predictions gt_predictions.cpp)

# Command-line tests on the tiny KITTI-layout world of tests/eval_kitti_fixture.h, which
# make_fixture writes first (a CTest fixture). They write only below this build folder.
if(ZDEPTH_BUILD_TESTS)
  enable_testing()
  add_executable(evaluate_kitti_make_fixture make_fixture.cpp)
  target_link_libraries(evaluate_kitti_make_fixture PRIVATE zdepth_core)
  target_include_directories(evaluate_kitti_make_fixture PRIVATE ${PROJECT_SOURCE_DIR})
  set(world ${CMAKE_CURRENT_BINARY_DIR}/cli_world)
  set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
  set(cli_test ${PROJECT_SOURCE_DIR}/experiments/loss_landscape/cli_test.sh)
  add_test(NAME EvaluateKittiCli.MakeWorld COMMAND evaluate_kitti_make_fixture ${world})
  set_tests_properties(EvaluateKittiCli.MakeWorld PROPERTIES FIXTURES_SETUP evaluate_kitti_world)
  set(eigen --split eigen --gt_path ${world})
  set(kitti --split kitti --gt_path ${world}/kitti2015 --kitti_focal 32 --kitti_baseline 0.5)
  function(evaluate_kitti_cli_fails name pattern)
    add_test(NAME EvaluateKittiCli.${name}
             COMMAND bash ${cli_test} fails $<TARGET_FILE:evaluate_kitti> "${pattern}" --out ${cli_out}/${name} ${ARGN})
    set_tests_properties(EvaluateKittiCli.${name} PROPERTIES FIXTURES_REQUIRED evaluate_kitti_world)
  endfunction()
  function(evaluate_kitti_cli_writes name file)
    add_test(NAME EvaluateKittiCli.${name}
             COMMAND bash ${cli_test} writes $<TARGET_FILE:evaluate_kitti> ${cli_out}/${name} ${file} ${ARGN})
    set_tests_properties(EvaluateKittiCli.${name} PROPERTIES FIXTURES_REQUIRED evaluate_kitti_world)
  endfunction()
  evaluate_kitti_cli_fails(NoSplit "give --split" --predicted_disp_path ${world}/disparities.npy --gt_path ${world})
  evaluate_kitti_cli_fails(UnknownSplit "--split must be 'eigen', 'kitti' or 'dense', not 'godard'"
                           --split godard --predicted_disp_path ${world}/disparities.npy --gt_path ${world})
  evaluate_kitti_cli_fails(BothCrops "choose one of --garg_crop and --eigen_crop"
                           ${eigen} --predicted_disp_path ${world}/disparities.npy --garg_crop --eigen_crop)
  evaluate_kitti_cli_fails(UnknownD1Rule "--d1_rule must be 'monodepth' or 'devkit', not 'strict'"
                           ${kitti} --predicted_disp_path ${world}/disparities.npy --d1_rule strict)
  evaluate_kitti_cli_fails(CountMismatch "predictions '.*disparities_2.npy': 2 images, but the test list '.*eigen_test_files.txt' has 3"
                           ${eigen} --predicted_disp_path ${world}/disparities_2.npy)
  evaluate_kitti_cli_fails(KittiCountMismatch "predictions '.*disparities_2.npy': 2 images, but the test list '.*disp_noc_0' has 3"
                           ${kitti} --predicted_disp_path ${world}/disparities_2.npy)
  evaluate_kitti_cli_fails(NpyRank2 "'.*disparities_rank2.npy'.*rank 2"
                           ${eigen} --predicted_disp_path ${world}/disparities_rank2.npy)
  evaluate_kitti_cli_fails(NpyFloat64 "'.*disparities_f8.npy'.*'<f8'"
                           ${eigen} --predicted_disp_path ${world}/disparities_f8.npy)
  evaluate_kitti_cli_fails(NpyMissing "'.*nowhere.npy'" ${eigen} --predicted_disp_path ${world}/nowhere.npy)
  evaluate_kitti_cli_fails(NanInPredictions "predictions '.*disparities_nan.npy': image 2 has value nan at \\(x 40, y 20\\)"
                           ${eigen} --predicted_disp_path ${world}/disparities_nan.npy)
  evaluate_kitti_cli_fails(MissingVelodyne "'.*velodyne_points/data/0000000003.bin'"
                           ${eigen} --predicted_disp_path ${world}/disparities.npy
                           --filenames_file ${world}/list_missing_velodyne.txt)
  evaluate_kitti_cli_fails(MissingCalibration "'.*2011_09_27/calib_cam_to_cam.txt'"
                           ${eigen} --predicted_disp_path ${world}/disparities.npy
                           --filenames_file ${world}/list_missing_calibration.txt)
  evaluate_kitti_cli_fails(EmptyMask "test image '.*0000000000.png': no ground-truth pixel inside the evaluation mask"
                           ${eigen} --predicted_disp_path ${world}/disparities.npy --min_depth 50)
  evaluate_kitti_cli_fails(KittiWidthNotInTable "no KITTI focal length for width 64"
                           --split kitti --gt_path ${world}/kitti2015 --predicted_disp_path ${world}/disparities.npy)
  evaluate_kitti_cli_fails(StrayArgument "unexpected argument 'extra'" ${eigen} --predicted_disp_path ${world}/disparities.npy extra)
  evaluate_kitti_cli_writes(EigenWithConfidence sparsification.png ${eigen} --garg_crop
                            --predicted_disp_path ${world}/disparities.npy --predicted_conf_path ${world}/confidence.npy)
  evaluate_kitti_cli_writes(KittiSplit metrics.json ${kitti} --predicted_disp_path ${world}/disparities.npy)
  evaluate_kitti_cli_writes(DenseSplit per_image.csv --split dense --gt_path ${world}
                            --predicted_disp_path ${world}/disparities.npy --predicted_conf_path ${world}/confidence.npy)
  # The three splits on a tiny world of the synthetic-world generator (issue 10).
  if(EXISTS ${PROJECT_SOURCE_DIR}/experiments/synthesize_kitti/CMakeLists.txt)
    add_test(NAME EvaluateKittiCli.ThreeSplitsOnASyntheticWorld
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/synthetic_world_test.sh $<TARGET_FILE:synthesize_kitti>
                     $<TARGET_FILE:evaluate_kitti_gt_predictions> $<TARGET_FILE:evaluate_kitti>
                     ${CMAKE_CURRENT_BINARY_DIR}/synthetic)
  endif()
endif()
