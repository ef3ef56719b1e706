#ifndef ZDEPTH_SRC_LOSSES_CONFIDENCE_LOSS_H_
#define ZDEPTH_SRC_LOSSES_CONFIDENCE_LOSS_H_

// ConfidenceNet loss (paper, Eq. 9), as a mean over the full-resolution pixels:
//
//   L_conf = (1 / count) sum_k | (1 - L_PM_k) - P_k |
//
// L_PM_k is the per-pixel patch matching loss of the left view at full resolution (Eq.
// 8: confidence ~ 1 - L_PM), a constant target: the caller passes a copy made in the
// DepthNet forward (StereoLossForwardBackward's lpm_left_full), and no gradient flows
// back to it, the paper's "static copy". The Ceres reference is ConfidenceCost.
// Backward: d L_conf / d P_k = sign(P_k - (1 - L_PM_k)) / count (sign(0) = 0).
//
// Shapes: target_lpm, confidence, grad_confidence (count) = (H_0, W_0) of one item.

#include <cmath>
#include <cstddef>

#include "src/image/scalar.h"

namespace zdepth {

// Returns L_conf; grad_confidence (count) or null: += scale * d L_conf / d P.
template <typename T>
double ConfidenceLoss(const T* target_lpm, const T* confidence, std::size_t count,
                      T* grad_confidence, double scale) {
  double sum = 0.0;
  const double factor = scale / static_cast<double>(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double r = static_cast<double>(confidence[k]) - (1.0 - static_cast<double>(target_lpm[k]));
    sum += std::abs(r);
    if (grad_confidence != nullptr) grad_confidence[k] += static_cast<T>(factor * SignOf(r));
  }
  return sum / static_cast<double>(count);
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_CONFIDENCE_LOSS_H_
