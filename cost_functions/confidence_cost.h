#ifndef ZDEPTH_COST_FUNCTIONS_CONFIDENCE_COST_H_
#define ZDEPTH_COST_FUNCTIONS_CONFIDENCE_COST_H_

// ConfidenceNet loss of one pixel (paper, Eq. 9):
//
//   residual = | (1 - L_PM(x, y)) - P(x, y) |
//
// L_PM(x, y) is the patch matching loss of the left view at (x, y) (ZnccPatchCost's
// residual), a constant here: the paper's static copy, so no derivative reaches the
// disparity through the target. Parameter: P(x, y), the ConfidenceNet output (1 value).
// The residual is the loss itself; wrap it in SqrtResidual for a least-squares Problem.

#include <cmath>

#include <ceres/ceres.h>

namespace zdepth {

struct ConfidenceCost {
  explicit ConfidenceCost(double target_lpm) : target_lpm(target_lpm) {}

  template <typename T>
  bool operator()(const T* const confidence, T* residual) const {
    using std::abs;
    residual[0] = abs(T(1.0 - target_lpm) - confidence[0]);
    return true;
  }

  static ceres::CostFunction* Create(double target_lpm) {
    return new ceres::AutoDiffCostFunction<ConfidenceCost, 1, 1>(new ConfidenceCost(target_lpm));
  }

  const double target_lpm;  // L_PM(x, y), a constant
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_CONFIDENCE_COST_H_
