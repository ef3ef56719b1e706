#ifndef ZDEPTH_COST_FUNCTIONS_EDGE_AWARE_SMOOTHNESS_COST_H_
#define ZDEPTH_COST_FUNCTIONS_EDGE_AWARE_SMOOTHNESS_COST_H_

// Edge-aware disparity smoothness of one pixel along one axis (paper, Eq. 6):
//
//   axis x:  residual = | d(x+1, y) - d(x, y) | * exp(-|I(x+1, y) - I(x, y)|)
//   axis y:  residual = | d(x, y+1) - d(x, y) | * exp(-|I(x, y+1) - I(x, y)|)
//
// forward differences; the image term is a constant weight (src/image/edge_weight.h).
// Eq. 6's per-pixel term is the sum of the two axes: build one functor per axis (a
// pixel in the last column has no x term, one in the last row no y term).
// Parameters: d(x, y) and the neighbour's disparity (1 value each). The residual is the
// loss itself; wrap it in SqrtResidual for a least-squares Problem.

#include <cmath>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "src/image/edge_weight.h"
#include "src/image/image.h"

namespace zdepth {

struct EdgeAwareSmoothnessCost {
  explicit EdgeAwareSmoothnessCost(double weight) : weight(weight) {}

  template <typename T>
  bool operator()(const T* const d, const T* const d_next, T* residual) const {
    using std::abs;
    residual[0] = abs(d_next[0] - d[0]) * T(weight);
    return true;
  }

  // image: the view the disparity belongs to; (x, y) must have a neighbour along axis.
  static ceres::CostFunction* Create(const Image& image, int x, int y, Axis axis) {
    CHECK(axis == Axis::kX ? x + 1 < image.width : y + 1 < image.height)
        << "no forward neighbour for (" << x << ", " << y << ")";
    return new ceres::AutoDiffCostFunction<EdgeAwareSmoothnessCost, 1, 1, 1>(
        new EdgeAwareSmoothnessCost(EdgeWeight(image, x, y, axis)));
  }

  const double weight;  // exp(-|dI|) along the axis
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_EDGE_AWARE_SMOOTHNESS_COST_H_
