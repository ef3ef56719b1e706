#ifndef ZDEPTH_SRC_OPTIMIZE_STEREO_LEVELS_H_
#define ZDEPTH_SRC_OPTIMIZE_STEREO_LEVELS_H_

// The images one pyramid level of the per-image disparity optimisation reads, shared by
// every functor built on the level (the functors hold std::shared_ptr<const Image>).

#include <memory>
#include <vector>

#include "src/image/image.h"

namespace zdepth {

struct StereoLevel {
  std::shared_ptr<const Image> left, right;            // colour (or grey) views
  std::shared_ptr<const Image> left_grey, right_grey;  // for ZnccPatchCost
  int width() const { return left->width; }
  int height() const { return left->height; }
};

// Level 0 is the given pair; level k + 1 is the area-averaged half of level k
// (src/image/pyramid.h).
std::vector<StereoLevel> BuildStereoLevels(const Image& left, const Image& right, int levels);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_STEREO_LEVELS_H_
