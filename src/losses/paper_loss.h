#ifndef ZDEPTH_SRC_LOSSES_PAPER_LOSS_H_
#define ZDEPTH_SRC_LOSSES_PAPER_LOSS_H_

// The paper's total loss (Eq. 2 with "Multi-scale Implementation"), defined once. The
// trainer's fused loss (stereo_loss.h), the Ceres reference of the gradient check
// (src/gradcheck/ceres_loss_reference.h) and the per-image optimiser's energy
// (src/optimize/paper_energy.h) all take their weights, patch sizes, units and means
// from here.
//
// Disparity d^{s,v} of scale s (W_s x H_s; s = 0..3: full, 1/2, 1/4, 1/8) and view v
// (left, right) is a fraction of the width, as DepthNet outputs it (Godard et al., whose
// smoothness and consistency losses the paper adopts, predict and regularise disparity in
// this unit). Every per-pixel term is one cost_functions/ functor (or the trainer's layer
// that computes the same function) evaluated at the disparity in pixels of the scale,
// p = W_s d, and then expressed in the definition's unit:
//
//   term   per-pixel functor at p            unit factor u_X(W_s)   value
//   L_PM   ZnccPatchCost, patch n_s          1                      in (0, 1]     (Eq. 3-4)
//   L_VR   ViewReconstructionCost            1                      intensity     (Eq. 5)
//   L_DS   EdgeAwareSmoothnessCost, x + y    1 / W_s                width units   (Eq. 6)
//   L_DC   LrConsistencyCost                 1 / W_s                width units   (Eq. 7)
//
// L_DS and L_DC are homogeneous of degree 1 in the disparity (|p(x+1) - p(x)| and
// |p_l - p_r(x - p_l)|), so dividing the pixel value by W_s is exactly the same formula
// evaluated on the fractions, with the other view still sampled at x -+ p pixels.
//
//   L_X^{s,v} = u_X(W_s) / (H_s W_s) * sum_{x,y} l_X(x, y)          (per-pixel mean)
//   L_X       = 1 / (2 * 4) * sum_s sum_v L_X^{s,v}                 (mean over views and scales)
//   L_total   = w_p L_PM + w_v L_VR + w_d L_DS + w_c L_DC           (Eq. 2)
//
// with the paper's w_p = 0.5, w_v = 1, w_d = 0.1, w_c = 1 and n_s = 5, 5, 7, 9
// (Implementation Details; "Multi-scale Implementation": "all of our loss functions are
// computed for each of these 4 scales, and for each of left and right images/disparities.
// We take the means of these loss functions as the final loss").
//
// Appearance variant (issue 11, --loss ssim_l1): Godard et al.'s (monodepth, CVPR 2017)
// appearance term in place of w_p L_PM + w_v L_VR:
//
//   L_SSIM^{s,v} = 1 / ((H_s - 2)(W_s - 2)) * sum_{interior x,y} l_SSIM(x, y)   (SsimCost)
//   L_total      = alpha L_SSIM + (1 - alpha) L_VR + w_d L_DS + w_c L_DC,  alpha = 0.85
//
// l_SSIM(x, y) = (1/C) sum_c clip((1 - SSIM_c(x, y)) / 2, 0, 1) of the 3x3 window centred
// at (x, y) of the target view against the same window of the other view warped at each
// sample's own disparity (src/losses/ssim_loss.h). monodepth pools with VALID padding, so
// SSIM exists on the (H_s - 2) x (W_s - 2) interior only and its mean is over those
// pixels and the channels (tf.reduce_mean of the (N, H-2, W-2, 3) map); its L1 term,
// mean |I - I_warped| over all pixels and channels, is L_VR exactly. L_PM is still
// computed (the ConfidenceNet target) and reported, with weight 0.

#include <array>
#include <string>

#include "src/image/patch_statistics.h"
#include "src/image/pyramid.h"

namespace zdepth {

enum class LossTerm { kNone, kPatchMatching, kViewReconstruction, kSmoothness, kConsistency, kSsim };

// The four terms of Eq. 2 in the order every array of per-term values uses.
constexpr LossTerm kPaperTerms[4] = {LossTerm::kPatchMatching, LossTerm::kViewReconstruction,
                                     LossTerm::kSmoothness, LossTerm::kConsistency};
// Every term the loss computes: Eq. 2's four, then the SSIM appearance term.
constexpr int kLossTermCount = 5;
constexpr LossTerm kLossTerms[kLossTermCount] = {LossTerm::kPatchMatching, LossTerm::kViewReconstruction,
                                                 LossTerm::kSmoothness, LossTerm::kConsistency,
                                                 LossTerm::kSsim};

// "pm", "vr", "ds", "dc", "ssim" ("none" for kNone); ParseLossTerm returns false on other names.
std::string LossTermName(LossTerm term);
bool ParseLossTerm(const std::string& name, LossTerm* term);

constexpr int kLossScales = kPyramidLevels;  // 4
constexpr int kLossViews = 2;
// The weight of one scale-view mean L_X^{s,v} in L_X.
constexpr double kScaleViewMean = 1.0 / (kLossViews * kLossScales);

struct LossWeights {  // Eq. 2
  double pm = 0.5;  // w_p
  double vr = 1.0;  // w_v
  double ds = 0.1;  // w_d
  double dc = 1.0;  // w_c
  double of(LossTerm term) const;  // 0 for kNone and kSsim (not a term of Eq. 2)
};

// Factor u_X(W_s) from the per-pixel functor value (disparity in pixels of a scale of
// width `width`) to the definition's unit.
double TermUnitFactor(LossTerm term, int width);

// The pixels a term's per-pixel mean runs over: W H, or (W - 2)(H - 2) for L_SSIM.
double TermPixelCount(LossTerm term, int width, int height);

// The appearance part of the total: the paper's w_p L_PM + w_v L_VR, or Godard et al.'s
// alpha L_SSIM + (1 - alpha) L_VR (--loss ssim_l1).
enum class AppearanceLoss { kZnccL1, kSsimL1 };

struct StereoLossOptions {
  LossWeights weights;
  AppearanceLoss appearance = AppearanceLoss::kZnccL1;
  double ssim_alpha = 0.85;  // alpha of kSsimL1 (monodepth's alpha_image_loss)
  std::array<int, kLossScales> patch_sizes{{5, 5, 7, 9}};  // full to 1/8, odd, <= 15
  double zncc_epsilon = kZnccEpsilon;
  // Negative control of the gradient checks and the learning test only: the backward of
  // this term runs with its sign flipped, a deliberately wrong derivative that a check
  // must catch.
  LossTerm flipped_backward = LossTerm::kNone;
};

// Empty if the options are usable, else a message naming the bad value.
std::string ValidateStereoLossOptions(const StereoLossOptions& options);

// d L_total / d L_X: Eq. 2's w_X (0 for L_SSIM) under kZnccL1; alpha, 1 - alpha, w_d,
// w_c for L_SSIM, L_VR, L_DS, L_DC (0 for L_PM) under kSsimL1.
double TotalWeight(const StereoLossOptions& options, LossTerm term);

// Whether the loss computes the term at all (L_SSIM only under kSsimL1).
bool TermComputed(const StereoLossOptions& options, LossTerm term);

struct ScaleLossTerms {  // L_X^{s,left} + L_X^{s,right}, halved: one scale's mean over the views
  double pm = 0.0, vr = 0.0, ds = 0.0, dc = 0.0, ssim = 0.0;
};

struct LossTerms {
  double pm = 0.0, vr = 0.0, ds = 0.0, dc = 0.0;  // L_X, averaged over views and scales
  double ssim = 0.0;                               // L_SSIM (0 unless kSsimL1)
  double total = 0.0;                              // Eq. 2, or its kSsimL1 variant
  std::array<ScaleLossTerms, kLossScales> per_scale;
};

// Per-scale, per-view means L_X^{s,v} in the definition's unit, [s][term of kLossTerms][v].
using ScaleViewMeans = std::array<std::array<std::array<double, kLossViews>, kLossTermCount>, kLossScales>;

// The terms from the per-scale, per-view means: fills per_scale, the means and the total.
LossTerms CombineScaleViewMeans(const ScaleViewMeans& means, const StereoLossOptions& options);

double WeightedTotal(const LossWeights& weights, double pm, double vr, double ds, double dc);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_PAPER_LOSS_H_
