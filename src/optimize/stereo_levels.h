#ifndef ZDEPTH_SRC_OPTIMIZE_STEREO_LEVELS_H_
#define ZDEPTH_SRC_OPTIMIZE_STEREO_LEVELS_H_

// The images one pyramid level of the per-image disparity optimisation reads, shared by
// every functor built on the level (the functors hold std::shared_ptr<const Image>).
//
// The right view's patch matching term, L_PM(x, y) with the right patch N_{x,y} matched
// against the left one at x + d_r, is ZnccPatchCost on the mirrored pair: mirroring both
// views (column x -> W - 1 - x) turns the right view into a "left" view whose match lies
// at X - d_r in the mirrored left image, which is ZnccPatchCost's convention. ZNCC does
// not depend on the order of the samples, so the loss is the same.

#include <memory>
#include <vector>

#include "src/image/image.h"

namespace zdepth {

struct StereoLevel {
  std::shared_ptr<const Image> left, right;            // colour (or grey) views
  std::shared_ptr<const Image> left_grey, right_grey;  // for ZnccPatchCost
  std::shared_ptr<const Image> right_grey_mirrored, left_grey_mirrored;
  int width() const { return left->width; }
  int height() const { return left->height; }
};

// Column x -> width - 1 - x.
Image MirrorColumns(const Image& image);

// Level 0 is the given pair; level k + 1 is the area-averaged half of level k
// (src/image/pyramid.h).
std::vector<StereoLevel> BuildStereoLevels(const Image& left, const Image& right, int levels);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_STEREO_LEVELS_H_
