#ifndef ZDEPTH_SRC_LOSSES_PATCH_MATCHING_LOSS_H_
#define ZDEPTH_SRC_LOSSES_PATCH_MATCHING_LOSS_H_

// Patch matching loss L_PM of one view at one scale (paper, Eq. 3-4), the trainer's
// forward/backward pair; the Ceres reference is ZnccPatchCost (same view convention).
//
//   l(x, y) = 1 - (1 + C(T(N_{x,y}), S(N_{x + s d(x,y), y}))) / 2        in (0, 1]
//   L_PM    = (1 / (H W)) sum_{x, y} l(x, y)
//
// T is the grey image of the view the disparity belongs to (target), S the other view's
// grey image (source), s = SampleDirection(view): the left view matches I_l(N_{x,y})
// with I_r(N_{x-d_l,y}) as Eq. 3 writes, the right view I_r(N_{x,y}) with
// I_l(N_{x+d_r,y}). N is the n x n patch, every source sample shifted by the centre
// disparity (fronto-parallel), read with the shared sampler (clamped at the borders);
// C is the regularised ZNCC of src/image/patch_statistics.h. Rows beyond the image
// read the edge row.
//
// Backward: with source samples s_k at x + i + s d, d s_k / d d = s * slope_k, so
//   d l / d d = -1/2 * s * sum_k dC/ds_k slope_k           (ShiftedPatchZncc's derivative).
//
// Units: disparity values times pixels_per_unit are pixels at this scale (W for the
// network's width fractions, 1 for pixels); the gradient is with respect to the values
// as given (the chain rule through pixels_per_unit is included).
//
// Shapes: target_grey, source_grey (1, H, W); disparity, loss_map, grad (H, W).

#include "src/image/image.h"
#include "src/image/stereo_view.h"
#include "src/losses/pixelwise_derivative.h"

namespace zdepth {

using PatchMatchingCache = PixelwiseDerivativeCache;  // d l / d d per pixel

// Returns L_PM. loss_map (H, W) or null: l(x, y) (the confidence target at full scale);
// cache or null (forward only).
template <typename T>
double PatchMatchingForward(const Image& target_grey, const Image& source_grey, View view,
                            int patch_size, double epsilon, const T* disparity,
                            double pixels_per_unit, T* loss_map, PatchMatchingCache* cache);

// The forward's work for row y, shared with the fused multi-scale loss: returns the sum
// of l(x, y) over the row and writes loss_row (W) and dloss_dd_row (W, d l / d d in
// pixels) where non-null. Inputs as PatchMatchingForward (disparity the whole (H, W)
// map), already validated.
template <typename T>
double PatchMatchingRow(const Image& target_grey, const Image& source_grey, View view, int patch_size,
                        double epsilon, const T* disparity, double pixels_per_unit, int y,
                        T* loss_row, double* dloss_dd_row);

// grad_disparity (H, W) += dloss * d L_PM / d disparity.
template <typename T>
void PatchMatchingBackward(const PatchMatchingCache& cache, double dloss, T* grad_disparity) {
  PixelwiseBackward(cache, dloss, grad_disparity);
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_PATCH_MATCHING_LOSS_H_
