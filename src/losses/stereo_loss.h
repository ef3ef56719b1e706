#ifndef ZDEPTH_SRC_LOSSES_STEREO_LOSS_H_
#define ZDEPTH_SRC_LOSSES_STEREO_LOSS_H_

// The DepthNet training loss of one batch item (paper, Eq. 2 and "Multi-scale
// Implementation"), forward and analytic backward to the network's disparity outputs.
//
// Input convention (DepthNet): for each scale s = 0..3 (full, 1/2, 1/4, 1/8; sizes
// W_s x H_s of StereoPyramid level s) a (2, H_s, W_s) map, channel 0 the left disparity,
// channel 1 the right, each a fraction of the image width (0.3 sigmoid); the gradient
// returned is with respect to the fractions.
//
// The loss is the one definition of src/losses/paper_loss.h: per scale s and view v the
// per-pixel means of the layers (see their headers), run with pixels_per_unit = W_s so
// that every sample is taken at W_s d pixels, L_DS and L_DC then times TermUnitFactor
// (1 / W_s: width units), means over views and scales, weights of Eq. 2.
//
// Arithmetic is in double for both instantiations (float for training, double for the
// gradient checks): T is the storage type of the network's tensors, so the float path
// runs exactly the code the double checks verify.
//
// Under AppearanceLoss::kSsimL1 the SSIM layer (ssim_loss.h) joins the row kernels. Its
// backward reads the window coefficients of rows y-1..y+1, so it runs as a second
// parallel loop over all rows after the first has stored them (one barrier), each row
// again writing only its own gradient row.
//
// Forward and backward are fused: L_total is a fixed linear combination of the per-scale,
// per-view means, so each term's upstream gradient (scale * w / 8) is known before the
// forward, and every row of every scale is finished (all terms, both views, values and
// gradients) by one thread, from the layers' row kernels. One OpenMP parallel loop over
// all rows of all scales per call; rows write only their own gradient rows (L_DS's
// backward is gathered, L_DC's taps lie on the same row), so there are no races, and the
// partial sums are added in row order: results do not depend on the thread count.
// Called from inside a parallel region (e.g. a loop over batch items), it runs serially
// (OpenMP's default: no nested parallelism), with per-thread workspaces.

#include <array>
#include <vector>

#include "src/image/patch_statistics.h"
#include "src/image/pyramid.h"
#include "src/losses/disparity_smoothness_loss.h"
#include "src/losses/lr_consistency_loss.h"
#include "src/losses/paper_loss.h"
#include "src/losses/patch_matching_loss.h"
#include "src/losses/ssim_loss.h"
#include "src/losses/stereo_pyramid.h"
#include "src/losses/view_reconstruction_loss.h"

namespace zdepth {

// Storage reused across calls (sized on first use, no reallocation after): the partial
// sums of every row of every scale. One per thread that calls StereoLossForwardBackward
// concurrently.
struct StereoLossWorkspace {
  // [row of any scale][term of kLossTerms * 2 + view]
  std::vector<std::array<double, 2 * kLossTermCount>> row_sums;
  // [scale][view]: SsimCache::coefficients of that scale and view (kSsimL1 backward only)
  std::array<std::array<std::vector<double>, kLossViews>, kPyramidLevels> ssim_coefficients;
};

// pyramid:         BuildStereoPyramid of the item's (left, right) pair
// disparity[s]:    (2, H_s, W_s) width fractions of this item
// grad[s]:         (2, H_s, W_s), += scale * d L_total / d disparity[s]; all null: forward only
// scale:           factor of the gradient (e.g. 1/N for the batch mean); not applied to the
//                  returned values
// lpm_left_full:   (H_0, W_0) or null: per-pixel L_PM of the left view at full resolution,
//                  the ConfidenceNet target (Eq. 8-9)
// workspace:       null: a thread-local one
// left_weight:     (H_0, W_0) or null: a weight omega >= 0 per pixel of the left view's
//                  full-scale L_PM and L_VR, L_X^{0,left} = 1 / (H_0 W_0) sum omega l_X.
//                  Not the paper's: a diagnostic of how much a pixel's share of the loss
//                  matters (issue 25, the thin structures). lpm_left_full stays unweighted.
// Throws std::invalid_argument on invalid options or a non-finite disparity.
template <typename T>
LossTerms StereoLossForwardBackward(const StereoPyramid& pyramid,
                                    const std::array<const T*, kPyramidLevels>& disparity,
                                    const std::array<T*, kPyramidLevels>& grad, double scale,
                                    const StereoLossOptions& options, T* lpm_left_full = nullptr,
                                    StereoLossWorkspace* workspace = nullptr, const float* left_weight = nullptr);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_STEREO_LOSS_H_
