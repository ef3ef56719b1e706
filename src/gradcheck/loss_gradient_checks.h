#ifndef ZDEPTH_SRC_GRADCHECK_LOSS_GRADIENT_CHECKS_H_
#define ZDEPTH_SRC_GRADCHECK_LOSS_GRADIENT_CHECKS_H_

// Gradient checks of the trainer's loss layers against the Ceres functors
// (ceres_loss_reference.h), in double precision on random data: the rows of
// experiments/gradcheck's "terms" section and of tests/loss_gradient_test.cpp.
//
// Data: random colour images (3 channels, independent uniform [0, 1] pixels, so every
// patch has texture), grey = channel mean, and random disparities: per-scale terms in
// pixels uniform in [-0.1 W, 0.35 W] (samples leave the image on both sides, for both
// views), the multi-scale total in width fractions uniform in [-0.02, 0.32] (the
// network's 0.3 sigmoid range, widened to reach both borders). Sub-pixel positions are
// not kept away from the sampler's kinks: both sides take the same taps for the same
// position (the right-hand slope at a pixel centre), and no finite differences are
// involved. The L1 terms' kinks (|r| at r = 0) have probability 0 with random data.
//
// Each row folds in the loss value (analytic vs reference) and every gradient entry, so
// a wrong forward fails too. relative error = |a - b| / max(|a|, |b|, floor).

#include "src/common/gradient_comparison.h"
#include "src/losses/stereo_loss.h"

namespace zdepth {

struct LossCheckConfig {
  unsigned seed = 5;
  double tolerance = 1e-8;  // on the max relative error
  double floor = 1e-13;     // absolute floor of the relative error's denominator
};

// Per-scale layers, both views, on 64x32 and 37x21 images.
GradientCheckRow CheckPatchMatchingGradient(const LossCheckConfig& config);  // "pm", n = 5, 7, 9
GradientCheckRow CheckViewReconstructionGradient(const LossCheckConfig& config);  // "vr"
GradientCheckRow CheckSmoothnessGradient(const LossCheckConfig& config);          // "ds"
GradientCheckRow CheckConsistencyGradient(const LossCheckConfig& config);         // "dc"
// "ssim": SsimForward/SsimBackward vs summed SsimCost, both views, on 64x32, 37x21 and
// 5x3 images (the last: 3 interior windows sharing most of their samples).
GradientCheckRow CheckSsimGradient(const LossCheckConfig& config);

// StereoLossForwardBackward (4 scales, both views, every term, paper weights) vs
// StereoLossReference on 64x32 and 72x40 pairs, with either appearance loss ("total",
// "total (ssim_l1)"). flipped: the negative control (a term whose backward sign is
// flipped; the row must then fail; kSsim needs kSsimL1, kPatchMatching kZnccL1).
GradientCheckRow CheckTotalGradient(const LossCheckConfig& config, LossTerm flipped = LossTerm::kNone,
                                    AppearanceLoss appearance = AppearanceLoss::kZnccL1);

// ConfidenceLoss vs ConfidenceReference on a random 64x32 target and confidence map.
GradientCheckRow CheckConfidenceGradient(const LossCheckConfig& config);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_GRADCHECK_LOSS_GRADIENT_CHECKS_H_
