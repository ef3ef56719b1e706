zdepth_add_experiment(gradcheck gradcheck.cpp)
