#ifndef ZDEPTH_SRC_LOSSES_STEREO_LOSS_H_
#define ZDEPTH_SRC_LOSSES_STEREO_LOSS_H_

// The DepthNet training loss of one batch item (paper, Eq. 2 and "Multi-scale
// Implementation"), forward and analytic backward to the network's disparity outputs.
//
// Input convention (DepthNet): for each scale s = 0..3 (full, 1/2, 1/4, 1/8; sizes
// W_s x H_s of StereoPyramid level s) a (2, H_s, W_s) map, channel 0 the left disparity,
// channel 1 the right, each a fraction of the image width (0.3 sigmoid). The losses work
// in pixels of that scale, d = fraction * W_s; the gradient returned is with respect to
// the fractions.
//
// For each scale s and view v in {left, right}, each term is a mean over the H_s W_s
// pixels of that scale (see the layer headers for the per-pixel definitions):
//   L_PM^{s,v}  patch matching, ZNCC, patch size n_s = 5, 5, 7, 9    (Eq. 3-4)
//   L_VR^{s,v}  view reconstruction, colour, mean over channels      (Eq. 5)
//   L_DS^{s,v}  edge-aware smoothness, x and y forward differences   (Eq. 6)
//   L_DC^{s,v}  left-right consistency                               (Eq. 7)
// and each term is averaged over the two views and the four scales,
//   L_X = (1/4) sum_s (1/2) sum_v L_X^{s,v},
//   L_total = w_p L_PM + w_v L_VR + w_d L_DS + w_c L_DC                (Eq. 2)
// with the paper's w_p = 0.5, w_v = 1, w_d = 0.1, w_c = 1.
//
// Arithmetic is in double for both instantiations (float for training, double for the
// gradient checks): T is the storage type of the network's tensors, so the float path
// runs exactly the code the double checks verify.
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
#include <string>
#include <vector>

#include "src/image/patch_statistics.h"
#include "src/image/pyramid.h"
#include "src/losses/disparity_smoothness_loss.h"
#include "src/losses/lr_consistency_loss.h"
#include "src/losses/patch_matching_loss.h"
#include "src/losses/stereo_pyramid.h"
#include "src/losses/view_reconstruction_loss.h"

namespace zdepth {

enum class LossTerm { kNone, kPatchMatching, kViewReconstruction, kSmoothness, kConsistency };

// "pm", "vr", "ds", "dc" ("none" for kNone); ParseLossTerm returns false on other names.
std::string LossTermName(LossTerm term);
bool ParseLossTerm(const std::string& name, LossTerm* term);

struct StereoLossOptions {
  double weight_pm = 0.5;  // w_p
  double weight_vr = 1.0;  // w_v
  double weight_ds = 0.1;  // w_d
  double weight_dc = 1.0;  // w_c
  std::array<int, kPyramidLevels> patch_sizes{{5, 5, 7, 9}};  // full to 1/8, odd, <= 15
  double zncc_epsilon = kZnccEpsilon;
  // Negative control of the gradient check only: the backward of this term runs with
  // its sign flipped, a deliberately wrong derivative the check must catch.
  LossTerm flipped_backward = LossTerm::kNone;
};

// Empty if the options are usable, else a message naming the bad value.
std::string ValidateStereoLossOptions(const StereoLossOptions& options);

struct ScaleLossTerms {  // one scale, averaged over the two views
  double pm = 0.0, vr = 0.0, ds = 0.0, dc = 0.0;
};

struct LossTerms {
  double pm = 0.0, vr = 0.0, ds = 0.0, dc = 0.0;  // averaged over views and scales
  double total = 0.0;                              // Eq. 2
  std::array<ScaleLossTerms, kPyramidLevels> per_scale;
};

// Storage reused across calls (sized on first use, no reallocation after): the partial
// sums of every row of every scale. One per thread that calls StereoLossForwardBackward
// concurrently.
struct StereoLossWorkspace {
  std::vector<std::array<double, 8>> row_sums;  // [row of any scale][term pm, vr, ds, dc][view]
};

// pyramid:         BuildStereoPyramid of the item's (left, right) pair
// disparity[s]:    (2, H_s, W_s) width fractions of this item
// grad[s]:         (2, H_s, W_s), += scale * d L_total / d disparity[s]; all null: forward only
// scale:           factor of the gradient (e.g. 1/N for the batch mean); not applied to the
//                  returned values
// lpm_left_full:   (H_0, W_0) or null: per-pixel L_PM of the left view at full resolution,
//                  the ConfidenceNet target (Eq. 8-9)
// workspace:       null: a thread-local one
// Throws std::invalid_argument on invalid options or a non-finite disparity.
template <typename T>
LossTerms StereoLossForwardBackward(const StereoPyramid& pyramid,
                                    const std::array<const T*, kPyramidLevels>& disparity,
                                    const std::array<T*, kPyramidLevels>& grad, double scale,
                                    const StereoLossOptions& options, T* lpm_left_full = nullptr,
                                    StereoLossWorkspace* workspace = nullptr);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_STEREO_LOSS_H_
