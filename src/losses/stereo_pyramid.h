#ifndef ZDEPTH_SRC_LOSSES_STEREO_PYRAMID_H_
#define ZDEPTH_SRC_LOSSES_STEREO_PYRAMID_H_

// The images the stereo losses read at the paper's four scales (full, 1/2, 1/4, 1/8;
// "Multi-scale Implementation"), built once per training pair: colour views from the
// area pyramid of src/image/pyramid.h (level s is floor(W/2^s) x floor(H/2^s), = W_0 >> s
// for the network's inputs), grey views (ToGrey of each colour level: mean of the
// channels) and the edge weights of Eq. 6 for each view.

#include <vector>

#include "src/image/image.h"
#include "src/image/pyramid.h"
#include "src/image/stereo_view.h"
#include "src/losses/disparity_smoothness_loss.h"

namespace zdepth {

struct StereoPyramid {
  // [scale s = 0..3]
  std::vector<Image> left, right;            // (C, H_s, W_s) colour, [0, 1]
  std::vector<Image> left_grey, right_grey;  // (1, H_s, W_s)
  std::vector<EdgeWeightMaps> left_edges, right_edges;

  int levels() const { return static_cast<int>(left.size()); }
  int width(int s) const { return left[s].width; }
  int height(int s) const { return left[s].height; }
  const Image& colour(View view, int s) const { return view == View::kLeft ? left[s] : right[s]; }
  const Image& grey(View view, int s) const { return view == View::kLeft ? left_grey[s] : right_grey[s]; }
  const EdgeWeightMaps& edges(View view, int s) const {
    return view == View::kLeft ? left_edges[s] : right_edges[s];
  }
};

// left, right: one rectified pair (C, H, W), same size and channels; the coarsest level
// must keep 2 x 2 pixels (W, H >= 16). Throws std::invalid_argument naming the problem.
StereoPyramid BuildStereoPyramid(const Image& left, const Image& right);

// The same into *pyramid, reusing its storage: a trainer that keeps one pyramid per batch
// slot and rebuilds it every step (augmented pairs) allocates nothing once sized.
void BuildStereoPyramid(const Image& left, const Image& right, StereoPyramid* pyramid);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_STEREO_PYRAMID_H_
