#ifndef ZDEPTH_COST_FUNCTIONS_LR_CONSISTENCY_COST_H_
#define ZDEPTH_COST_FUNCTIONS_LR_CONSISTENCY_COST_H_

// Left-right disparity consistency of one left pixel (paper, Eq. 7):
//
//   residual = | d_l(x, y) - d_r(x - d_l(x, y), y) |
//
// d_r is read with the shared bilinear sampler, so it depends on the two right
// disparities around u = x - d_l: d_r(i0, y) and d_r(i0 + 1, y) with
// i0 = LeftTap(clamp(u)). Which two depends on d_l: the functor is built for the taps
// of a given d_l (Create's d_l_at) and is exact while u stays in [i0, i0 + 1]
// (or clamped at the border); beyond, it extrapolates the same two taps linearly, so a
// solver must rebuild the problem when d_l moves u across a column (as
// optimize_disparity does between solves). Parameters: d_l(x, y), d_r(i0, y),
// d_r(i0 + 1, y), 1 value each. The residual is the loss itself; wrap it in
// SqrtResidual for a least-squares Problem. The right-view term of Eq. 7,
// | d_r(x, y) - d_l(x + d_r(x, y), y) |, is the same functor with the roles swapped
// and direction +1.

#include <cmath>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "src/image/horizontal_sampler.h"

namespace zdepth {

struct LrConsistencyCost {
  LrConsistencyCost(int x, int width, int i0, double direction)
      : x(x), width(width), i0(i0), direction(direction) {}

  // d: this view's disparity at (x, y); other0, other1: the other view's disparity at
  // columns i0 and i0 + 1 of row y.
  template <typename T>
  bool operator()(const T* const d, const T* const other0, const T* const other1,
                  T* residual) const {
    using std::abs;
    const T u = ClampToRow(T(static_cast<double>(x)) + T(direction) * d[0], width);
    residual[0] = abs(d[0] - Lerp(other0[0], other1[0], u - T(static_cast<double>(i0))));
    return true;
  }

  // The column i0 whose taps (i0, i0 + 1) the functor reads for disparity d_at.
  static int TapFor(int x, int width, double d_at, double direction) {
    return LeftTap(ClampToRow(x + direction * d_at, width), width);
  }

  // direction -1: left view (u = x - d_l); +1: right view (u = x + d_r).
  static ceres::CostFunction* Create(int x, int width, double d_at, double direction = -1.0) {
    CHECK_GE(width, 2);
    return new ceres::AutoDiffCostFunction<LrConsistencyCost, 1, 1, 1, 1>(
        new LrConsistencyCost(x, width, TapFor(x, width, d_at, direction), direction));
  }

  const int x;
  const int width;
  const int i0;            // left tap column in the other view's row
  const double direction;  // -1 left view, +1 right view
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_LR_CONSISTENCY_COST_H_
