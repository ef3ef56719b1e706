#ifndef ZDEPTH_TESTS_TINY_TRAINING_WORLD_H_
#define ZDEPTH_TESTS_TINY_TRAINING_WORLD_H_

// The end-to-end tests' world: 3 drives x 4 frames at 320x160, PNG, one test drive and a
// validation frame every 4 (6 training and 2 validation pairs with dense GT), no KITTI 2015.

#include <string>

#include "src/world/synthetic_kitti_world.h"

namespace zdepth::testing {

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

#endif  // ZDEPTH_TESTS_TINY_TRAINING_WORLD_H_
