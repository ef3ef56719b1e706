// Writes the tiny KITTI-layout world of tests/eval_kitti_fixture.h to the folder given as
// the only argument, for the evaluate_kitti command-line tests.

#include <cstdio>
#include <exception>

#include "tests/eval_kitti_fixture.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: evaluate_kitti_make_fixture DIR\n");
    return 2;
  }
  try {
    zdepth::testing::WriteEvalFixture(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate_kitti_make_fixture: error: %s\n", e.what());
    return 1;
  }
  std::printf("wrote the evaluation fixture world in %s\n", argv[1]);
  return 0;
}
