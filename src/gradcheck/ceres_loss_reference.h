#ifndef ZDEPTH_SRC_GRADCHECK_CERES_LOSS_REFERENCE_H_
#define ZDEPTH_SRC_GRADCHECK_CERES_LOSS_REFERENCE_H_

// The reference the trainer's loss layers (src/losses/) are verified against: the same
// losses summed from the Ceres autodiff functors of cost_functions/ over every pixel,
// with the same means and weights, each functor evaluated through
// ceres::CostFunction::Evaluate with Jacobians that are scattered into disparity-shaped
// gradient arrays. Nothing here shares code with the analytic backward passes except
// the functors' own forward math (sampler, patch statistics, warp error, edge weight).
//
// Each Add* call handles one view at one scale, disparity in pixels (H, W), and adds
//   weight * (1 / (H W)) * sum_pixels functor            to *value,
//   its derivative                                       to grad (and grad_other).

#include <array>
#include <cstddef>

#include "src/image/image.h"
#include "src/image/pyramid.h"
#include "src/image/stereo_view.h"
#include "src/losses/stereo_loss.h"

namespace zdepth {

// ZnccPatchCost(view) at every pixel.
void AddPatchMatchingReference(const Image& target_grey, const Image& source_grey, View view,
                               int patch_size, double epsilon, const double* disparity,
                               double weight, double* value, double* grad);

// ViewReconstructionCost(view) at every pixel.
void AddViewReconstructionReference(const Image& target, const Image& source, View view,
                                    const double* disparity, double weight, double* value,
                                    double* grad);

// EdgeAwareSmoothnessCost, axis x at every pixel with a right neighbour and axis y at
// every pixel with a lower neighbour; image: the view the disparity belongs to.
void AddSmoothnessReference(const Image& image, const double* disparity, double weight,
                            double* value, double* grad);

// LrConsistencyCost(direction of view) at every pixel, built for the taps of the
// current disparity; other: the other view's disparity (H, W).
void AddConsistencyReference(View view, int width, int height, const double* disparity,
                             const double* other, double weight, double* value, double* grad,
                             double* grad_other);

// SsimCost(view) at every interior pixel (its 9 window disparities), the mean over the
// (H - 2)(W - 2) interior pixels instead of H W.
void AddSsimReference(const Image& target, const Image& source, View view, const double* disparity,
                      double weight, double* value, double* grad);

// The one definition of src/losses/paper_loss.h summed from the functors (either
// appearance loss): disparity[s]
// (2, H_s, W_s) width fractions; grad[s] (2, H_s, W_s) += d L_total / d disparity[s].
// Returns the terms (pm, vr, ds, dc, ssim, total) summed the same way.
LossTerms StereoLossReference(const StereoPyramid& pyramid,
                              const std::array<const double*, kPyramidLevels>& disparity,
                              const StereoLossOptions& options,
                              const std::array<double*, kPyramidLevels>& grad);

// ConfidenceCost at every pixel: returns mean |(1 - L_PM) - P|; grad (count) += d / d P.
double ConfidenceReference(const double* target_lpm, const double* confidence, std::size_t count,
                           double* grad);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_GRADCHECK_CERES_LOSS_REFERENCE_H_
