#ifndef ZDEPTH_COST_FUNCTIONS_PHOTOMETRIC_L1_COST_H_
#define ZDEPTH_COST_FUNCTIONS_PHOTOMETRIC_L1_COST_H_

// Pixel-wise photometric loss, the loss the paper compares ZNCC against (Figure
// "l1_zncc", right panel):
//
//   residual = | I_l(x, y) - I_r(x - d, y) |
//
// averaged over channels, I_r read with the shared bilinear sampler. It is the
// left-view case of Eq. 5, so it delegates to ViewReconstructionCost; the name exists
// so a matching experiment reads as what it is. Parameter: d (1 value, pixels). The
// residual is the loss itself; see ViewReconstructionCost for least-squares use.

#include <memory>

#include <ceres/ceres.h>

#include "cost_functions/view_reconstruction_cost.h"
#include "src/image/image.h"

namespace zdepth {

struct PhotometricL1Cost {
  PhotometricL1Cost(const Image& left, std::shared_ptr<const Image> right, int x, int y)
      : left_view(View::kLeft, left, std::move(right), x, y) {}

  template <typename T>
  bool operator()(const T* const d, T* residual) const {
    return left_view(d, residual);
  }

  static ceres::CostFunction* Create(const Image& left, std::shared_ptr<const Image> right, int x,
                                     int y) {
    return new ceres::AutoDiffCostFunction<PhotometricL1Cost, 1, 1>(
        new PhotometricL1Cost(left, std::move(right), x, y));
  }

  const ViewReconstructionCost left_view;
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_PHOTOMETRIC_L1_COST_H_
