#ifndef ZDEPTH_SRC_LOSSES_SSIM_LOSS_H_
#define ZDEPTH_SRC_LOSSES_SSIM_LOSS_H_

// SSIM appearance loss L_SSIM of one view at one scale (Godard et al., CVPR 2017, the
// 0.85 part of their appearance term; the 0.15 L1 part is L_VR), the trainer's
// forward/backward pair; the Ceres reference is SsimCost (cost_functions/ssim_cost.h).
//
//   W_c(x, y) = S_c(x + s d(x, y), y)                         the warped source
//   l(x, y)   = (1/C) sum_c clip((1 - SSIM(T_c, W_c; 3x3 window at x, y)) / 2, 0, 1)
//   L_SSIM    = 1 / ((H - 2)(W - 2)) sum_{1 <= x <= W-2, 1 <= y <= H-2} l(x, y)
//
// T: the colour image of the view the disparity belongs to (target), S: the other view
// (source), s = SampleDirection(view), as L_VR (the left view from I_r at x - d_l, the
// right from I_l at x + d_r), read with the shared sampler (clamped samples have slope 0).
// SSIM is monodepth's (src/image/ssim_window.h); VALID pooling: only interior pixels
// have a window, hence the (H - 2)(W - 2) mean.
//
// Backward: each window's 9 warped samples sit at 9 different pixels, each moved by its
// own disparity, so a pixel's gradient gathers from the up to 9 windows that contain it:
//   d sum l / d d(x', y') = s sum_c dW_c/dx (x', y') sum_{windows w containing (x', y')}
//                           (a_w + b_w W_c(x', y') + c_w T_c(x', y')) / C
// with (a, b, c) of SsimWithSlopes per window and channel. The forward stores these
// coefficients per window centre; the gather then reads rows y'-1..y'+1 and writes only
// row y', so both passes are row-parallel without races.
//
// Units as PatchMatchingForward: disparity * pixels_per_unit is in pixels of this scale.
// Shapes: target, source (C, H, W), C = 1..4, H, W >= 3; disparity, loss_map, grad (H, W).

#include <cstddef>
#include <vector>

#include "src/image/image.h"
#include "src/image/stereo_view.h"

namespace zdepth {

struct SsimCache {
  std::vector<double> coefficients;  // (H, C, 3, W): (a, b, c) / C of the window at (x, y); 0 on the border
  std::vector<double> dsum_dd;       // (H, W): d (sum of l) / d d(x, y), d in pixels
  std::vector<double> row_sums;      // (H) partial sums of the forward
  double pixels_per_unit = 1.0;
  double count = 1.0;  // (H - 2)(W - 2)
};

// Size of one row of SsimCache::coefficients: C * 3 * W.
inline std::size_t SsimCoefficientRow(const Image& image) {
  return static_cast<std::size_t>(image.channels) * 3 * image.width;
}

// Throws std::invalid_argument unless target and source fit the layer (see Shapes).
void CheckSsimImages(const Image& target, const Image& source);

// Returns L_SSIM. loss_map (H, W) or null (0 on the border); cache or null (forward only).
template <typename T>
double SsimForward(const Image& target, const Image& source, View view, const T* disparity,
                   double pixels_per_unit, T* loss_map, SsimCache* cache);

// grad_disparity (H, W) += dloss * d L_SSIM / d disparity.
template <typename T>
void SsimBackward(const SsimCache& cache, double dloss, T* grad_disparity);

// The forward's work for window row y: returns sum_x l(x, y) (0 on the border rows);
// loss_row (W) or null; coefficient_row (C, 3, W) or null: row y of the coefficients.
template <typename T>
double SsimRow(const Image& target, const Image& source, View view, const T* disparity,
               double pixels_per_unit, int y, T* loss_row, double* coefficient_row);

// The backward's work for pixel row y: dsum_dd_row (W) = d (sum of l) / d d(x, y), d in
// pixels, from coefficients (H, C, 3, W) of every row (SsimRow's), rows y-1..y+1 read.
template <typename T>
void SsimGatherRow(const Image& target, const Image& source, View view, const T* disparity,
                   double pixels_per_unit, int y, const double* coefficients, double* dsum_dd_row);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_SSIM_LOSS_H_
