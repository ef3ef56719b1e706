#ifndef ZDEPTH_SRC_LOSSES_DISPARITY_TARGET_LOSS_H_
#define ZDEPTH_SRC_LOSSES_DISPARITY_TARGET_LOSS_H_

// Not the paper's loss: an L1 pull of the full-scale left disparity towards a given target,
// issue 25's capacity control for the thin structures. Can the net represent a frame's poles
// when a target holding them is given, rather than found through the photometric terms?
//
//   L_T = w_T / |V| * sum_{(x, y) in V} |d(x, y) - t(x, y)|,   V = {t > 0}   (width fractions)
//
// with d/dd(x, y) = w_T sign(d - t) / |V| on V (0 at d = t) and 0 elsewhere.

#include <cstddef>

namespace zdepth {

// d, target: n values; grad (n) or null: += scale * d L_T / d d. Returns L_T (0 if no target
// pixel is known).
double DisparityTargetL1(const float* d, const float* target, std::size_t n, double weight, float* grad,
                         double scale);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_DISPARITY_TARGET_LOSS_H_
