# The training program (issue 11); the machinery lives in src/data/ and src/training/.
zdepth_add_experiment(train main.cpp)

# Bad input is a clear error and a non-zero exit (the loss_landscape CLI test driver).
if(ZDEPTH_BUILD_TESTS)
  enable_testing()
  add_test(NAME TrainCli.AppearanceWeightsNeedNoAugmentation
           COMMAND bash ${PROJECT_SOURCE_DIR}/experiments/loss_landscape/cli_test.sh fails $<TARGET_FILE:train>
                   "--appearance_weights needs --augment=false"
                   --filenames_file ${PROJECT_SOURCE_DIR}/results/study/overfit_one_frame/frame.txt
                   --out ${CMAKE_CURRENT_BINARY_DIR}/train_cli_out --input_width 256 --input_height 128
                   --appearance_weights w.npy)
endif()
