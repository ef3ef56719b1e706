#ifndef ZDEPTH_SRC_LOSSES_LR_CONSISTENCY_LOSS_H_
#define ZDEPTH_SRC_LOSSES_LR_CONSISTENCY_LOSS_H_

// Left-right disparity consistency L_DC of one view at one scale (paper, Eq. 7), the
// trainer's forward/backward pair; the Ceres reference is LrConsistencyCost.
//
//   left view:  l(x, y) = | d_l(x, y) - d_r(x - d_l(x, y), y) |      (Eq. 7)
//   right view: l(x, y) = | d_r(x, y) - d_l(x + d_r(x, y), y) |      (its mirror)
//   L_DC = (1 / (H W)) sum_{x, y} l(x, y)
//
// The other view's disparity row is read with the shared sampler at
// u = x + s d (s = SampleDirection(view); clamped to the row, where it has no
// derivative with respect to d). With r = d - o(u), taps i0, i0 + 1 and weights w0, w1:
//   d l / d d       = sign(r) (1 - s (o(i0 + 1) - o(i0)))      (s slope term 0 if clamped)
//   d l / d o(i0)   = -sign(r) w0,   d l / d o(i0 + 1) = -sign(r) w1       (sign(0) = 0)
// so the backward writes into both views' gradients; the taps lie on row y, so rows stay
// independent (parallel over rows without races).
//
// Units as PatchMatchingForward: disparity * pixels_per_unit is in pixels of this scale,
// for both views. Shapes: disparity, other, loss_map, grads (H, W), row-major.

#include <vector>

#include "src/image/stereo_view.h"

namespace zdepth {

struct LrConsistencyCache {
  struct Pixel {
    double dself = 0.0;    // d l / d d(x, y)
    double dother0 = 0.0;  // d l / d o(i0, y)
    double dother1 = 0.0;  // d l / d o(i0 + 1, y)
    int i0 = 0;
  };
  int width = 0;
  int height = 0;
  std::vector<Pixel> pixels;     // (H, W)
  std::vector<double> row_sums;  // (H)
  double pixels_per_unit = 1.0;
};

// disparity: this view's (H, W); other: the other view's (H, W). Returns L_DC.
// loss_map (H, W) or null; cache or null (forward only).
template <typename T>
double LrConsistencyForward(View view, int width, int height, const T* disparity, const T* other,
                            double pixels_per_unit, T* loss_map, LrConsistencyCache* cache);

// grad_disparity, grad_other (H, W) += dloss * d L_DC / d (disparity, other).
template <typename T>
void LrConsistencyBackward(const LrConsistencyCache& cache, double dloss, T* grad_disparity,
                           T* grad_other);

// Row y of the forward (returns the row's sum; loss_row (W) and out_row (W, that row's
// cache entries) or null) and of the backward (factor = dloss * pixels_per_unit / (H W);
// writes rows y of both gradients), shared with the fused multi-scale loss.
template <typename T>
double LrConsistencyRow(View view, int width, const T* disparity, const T* other,
                        double pixels_per_unit, int y, T* loss_row, LrConsistencyCache::Pixel* out_row);
template <typename T>
void LrConsistencyBackwardRow(const LrConsistencyCache::Pixel* row, int width, int y, double factor,
                              T* grad_disparity, T* grad_other);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_LR_CONSISTENCY_LOSS_H_
