#ifndef ZDEPTH_TESTS_SYNTHETIC_WORLD_FIXTURE_H_
#define ZDEPTH_TESTS_SYNTHETIC_WORLD_FIXTURE_H_

// A tiny synthetic KITTI world generated on the fly into a temporary folder, for the
// synthetic_world_*_test files: 2 drives (1 train, 1 test) x 3 frames at a reduced size
// unless a test changes the options.

#include <string>

#include "src/world/synthetic_kitti_world.h"
#include "tests/kitti_test_files.h"

namespace zdepth::testing {

inline world::WorldOptions TinyWorldOptions(const std::string& out) {
  world::WorldOptions o;
  o.out = out;
  o.drives = 2;
  o.test_drives = 1;
  o.frames = 3;
  o.width = 320;
  o.height = 96;
  o.val_every = 2;
  return o;
}

}  // namespace zdepth::testing

#endif  // ZDEPTH_TESTS_SYNTHETIC_WORLD_FIXTURE_H_
