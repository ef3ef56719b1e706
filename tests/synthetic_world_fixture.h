#ifndef ZDEPTH_TESTS_SYNTHETIC_WORLD_FIXTURE_H_
#define ZDEPTH_TESTS_SYNTHETIC_WORLD_FIXTURE_H_

// Tiny synthetic KITTI worlds generated on the fly into a temporary folder: one for the
// synthetic_world_*_test files (2 drives (1 train, 1 test) x 3 frames at a reduced size
// unless a test changes the options), one for the training end-to-end tests.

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

// The training end-to-end tests' world: 3 drives x 4 frames at 320x160, PNG, one test drive
// and a validation frame every 4 (6 training and 2 validation pairs with dense GT), no KITTI
// 2015 frames.
inline world::WorldOptions TinyTrainingWorld(const std::string& out) {
  world::WorldOptions w;
  w.out = out;
  w.drives = 3;
  w.frames = 4;
  w.width = 320;
  w.height = 160;
  w.format = "png";
  w.test_drives = 1;
  w.val_every = 4;
  w.stereo_frames = 0;
  return w;
}

}  // namespace zdepth::testing

#endif  // ZDEPTH_TESTS_SYNTHETIC_WORLD_FIXTURE_H_
