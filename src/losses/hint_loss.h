#ifndef ZDEPTH_SRC_LOSSES_HINT_LOSS_H_
#define ZDEPTH_SRC_LOSSES_HINT_LOSS_H_

// Not the paper's loss: Depth Hints (Watson, Firman, Brostow, Turmukhambetov, ICCV 2019), issue
// 25's test of a target found by search for the thin structures. A hint h, a disparity found by
// search (experiments/study/depth_hints_main.cpp: the per-image optimiser of Eq. 2), supervises
// a pixel only where it explains the views better than the network's own disparity d, under the
// training loss's own full-scale appearance terms:
//
//   a_v(x; e) = sum_X w_X l_X(x; e)      X in {PM, VR, SSIM}: the per-pixel terms of view v at
//                                        scale 0 with disparity map e, w_X = TotalWeight
//   m_v(x)    = [h_v(x) > 0  and  a_v(x; h_v) < a_v(x; d_v)]
//   L_H       = w_H / (2 H W) * sum_{v in {left, right}} sum_x m_v(x) |d_v(x) - h_v(x)|
//
// in width fractions, with d L_H / d d_v(x) = w_H m_v(x) sign(d_v(x) - h_v(x)) / (2 H W) (0 at
// d = h); the mask carries no gradient (Depth Hints' stop-gradient on the comparison). Each
// pixel's l_PM, l_VR and l_SSIM (the fronto-parallel patch, the sample at x -+ d) depend on its
// own disparity only, so a_v(x; h_v) is a_v of the map h_v at x. Watson et al. pull
// log(1 + |D - H|) of depth at every scale; this is the L1 of disparity at full scale, the
// capacity control's pull (disparity_target_loss.h), so their weights compare.

#include <cstdint>

#include "src/image/stereo_view.h"
#include "src/losses/paper_loss.h"
#include "src/losses/stereo_pyramid.h"

namespace zdepth {

struct HintLossReport {
  double loss = 0.0;             // L_H
  double hinted_fraction = 0.0;  // mean of m_v over both views' pixels
};

// The mask of one view: m_v (H, W) into mask, 1 or 0, and where non-null a_v(x; d) and
// a_v(x; h) (H, W) into a_d, a_h. d, h: that view's (H, W) maps. For looking inside the term
// (experiments/study/hint_coverage_main.cpp); L_H below is computed from the same rows.
void HintMask(const StereoPyramid& pyramid, View view, const float* d, const float* h,
              const StereoLossOptions& options, std::uint8_t* mask, float* a_d = nullptr, float* a_h = nullptr);

// pyramid:   the item's StereoPyramid (scale 0 is used)
// disparity: (2, H, W) the network's full-scale left and right disparities, width fractions
// hint:      (2, H, W) the hints, width fractions (<= 0: none at that pixel)
// grad:      (2, H, W) or null: += scale * d L_H / d disparity
// masked:    false: m_v(x) = [h_v(x) > 0], every pixel with a hint supervised, whatever the
//            appearance terms say. Not Depth Hints: a supervised control (with GT hints and
//            Eq. 2's weights at 0, plain supervised training).
// Throws std::invalid_argument for invalid loss options or a negative weight.
HintLossReport HintLossForwardBackward(const StereoPyramid& pyramid, const float* disparity, const float* hint,
                                       const StereoLossOptions& options, double weight, float* grad, double scale,
                                       bool masked = true);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_HINT_LOSS_H_
