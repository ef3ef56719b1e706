#ifndef ZDEPTH_SRC_LOSSES_STEREO_PYRAMID_H_
#define ZDEPTH_SRC_LOSSES_STEREO_PYRAMID_H_

// The images the stereo losses read at the paper's four scales (full, 1/2, 1/4, 1/8;
// "Multi-scale Implementation"), built once per training pair: colour and grey views
// from the area pyramid of src/image/pyramid.h (level s is floor(W/2^s) x floor(H/2^s),
// = W_0 >> s for the network's inputs), and the edge weights of Eq. 6 for each view.
// Grey = mean of the colour channels of that level (ToGrey; area averaging commutes with
// it up to float rounding).

#include <array>

#include "src/image/image.h"
#include "src/image/pyramid.h"
#include "src/image/stereo_view.h"
#include "src/losses/disparity_smoothness_loss.h"

namespace zdepth {

struct StereoScale {
  Image left, right;            // (C, H_s, W_s) colour, [0, 1]
  Image left_grey, right_grey;  // (1, H_s, W_s)
  EdgeWeightMaps left_edges, right_edges;

  int width() const { return left.width; }
  int height() const { return left.height; }
  const Image& colour(View view) const { return view == View::kLeft ? left : right; }
  const Image& grey(View view) const { return view == View::kLeft ? left_grey : right_grey; }
  const EdgeWeightMaps& edges(View view) const { return view == View::kLeft ? left_edges : right_edges; }
};

struct StereoPyramid {
  std::array<StereoScale, kPyramidLevels> scales;
};

// left, right: one rectified pair (C, H, W), same size and channels; the coarsest level
// must keep 2 x 2 pixels (W, H >= 16). Throws std::invalid_argument naming the problem.
StereoPyramid BuildStereoPyramid(const Image& left, const Image& right);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_STEREO_PYRAMID_H_
