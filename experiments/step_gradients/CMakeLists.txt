# The analytic gradient of one training step, for the PyTorch twin's autograd check (issue 27).
zdepth_add_experiment(step_gradients main.cpp)
