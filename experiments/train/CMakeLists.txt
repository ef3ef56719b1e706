# The training program (issue 11); the machinery lives in src/data/ and src/training/.
zdepth_add_experiment(train main.cpp)
