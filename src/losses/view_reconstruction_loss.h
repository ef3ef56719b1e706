#ifndef ZDEPTH_SRC_LOSSES_VIEW_RECONSTRUCTION_LOSS_H_
#define ZDEPTH_SRC_LOSSES_VIEW_RECONSTRUCTION_LOSS_H_

// View reconstruction loss L_VR of one view at one scale (paper, Eq. 5), the trainer's
// forward/backward pair; the Ceres reference is ViewReconstructionCost.
//
//   l(x, y) = (1/C) sum_c | T_c(x, y) - S_c(x + s d(x, y), y) |     (WarpAbsError)
//   L_VR    = (1 / (H W)) sum_{x, y} l(x, y)
//
// T: the colour image of the view the disparity belongs to (target), S: the other view
// (source), s = SampleDirection(view): the left view is reconstructed from I_r at
// x - d_l, the right view (Eq. 5 as written) from I_l at x + d_r.
// Backward: d l / d d = s * d e / d source_x (WarpAbsErrorWithSlope: 0 where the sample
// is clamped; sign(0) = 0).
//
// Units as PatchMatchingForward: disparity * pixels_per_unit is in pixels of this scale.
// Shapes: target, source (C, H, W); disparity, loss_map, grad (H, W).

#include "src/image/image.h"
#include "src/image/stereo_view.h"
#include "src/losses/pixelwise_derivative.h"

namespace zdepth {

using ViewReconstructionCache = PixelwiseDerivativeCache;  // d l / d d per pixel

// Returns L_VR. loss_map (H, W) or null; cache or null (forward only).
template <typename T>
double ViewReconstructionForward(const Image& target, const Image& source, View view,
                                 const T* disparity, double pixels_per_unit, T* loss_map,
                                 ViewReconstructionCache* cache);

// The forward's work for row y (see PatchMatchingRow): loss_row, dloss_dd_row (W) or null.
template <typename T>
double ViewReconstructionRow(const Image& target, const Image& source, View view, const T* disparity,
                             double pixels_per_unit, int y, T* loss_row, double* dloss_dd_row);

// grad_disparity (H, W) += dloss * d L_VR / d disparity.
template <typename T>
void ViewReconstructionBackward(const ViewReconstructionCache& cache, double dloss, T* grad_disparity) {
  PixelwiseBackward(cache, dloss, grad_disparity);
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_VIEW_RECONSTRUCTION_LOSS_H_
