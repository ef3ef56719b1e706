# Inference with a training checkpoint (issue 11), writing monodepth's formats.
zdepth_add_experiment(predict main.cpp)
