#ifndef ZDEPTH_COST_FUNCTIONS_VIEW_RECONSTRUCTION_COST_H_
#define ZDEPTH_COST_FUNCTIONS_VIEW_RECONSTRUCTION_COST_H_

// View reconstruction loss of one pixel (paper, Eq. 5), for either target view:
//
//   right view:  residual = | I_r(x, y) - I_l(x + d_r(x, y), y) |
//   left view:   residual = | I_l(x, y) - I_r(x - d_l(x, y), y) |
//
// averaged over colour channels (src/image/warp_error.h), the source view read with
// the shared bilinear sampler. Parameter: the disparity of the target pixel (d_r or
// d_l, 1 value, pixels at the images' scale). The residual is the loss itself (for
// GradientProblem / Problem::Evaluate sums and gradient checks); wrap it in
// SqrtResidual for a least-squares Problem. |.| is not differentiable where the error
// is exactly 0; its autodiff derivative there is Jet's sign convention.

#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "src/image/image.h"
#include "src/image/stereo_view.h"
#include "src/image/warp_error.h"

namespace zdepth {

struct ViewReconstructionCost {
  // target: the view whose pixel (x, y) is reconstructed; source: the other view.
  ViewReconstructionCost(View target_view, const Image& target,
                         std::shared_ptr<const Image> source, int x, int y)
      : source(std::move(source)),
        x(x),
        y(y),
        direction(SampleDirection(target_view)),
        target_pixel(PixelValues(target, x, y)) {
    CHECK_EQ(target.channels, this->source->channels);
    CHECK_EQ(target.width, this->source->width);
    CHECK_EQ(target.height, this->source->height);
  }

  template <typename T>
  bool operator()(const T* const d, T* residual) const {
    residual[0] = WarpAbsError(*source, target_pixel.data(), y,
                               T(static_cast<double>(x)) + T(direction) * d[0]);
    return true;
  }

  static ceres::CostFunction* Create(View target_view, const Image& target,
                                     std::shared_ptr<const Image> source, int x, int y) {
    return new ceres::AutoDiffCostFunction<ViewReconstructionCost, 1, 1>(
        new ViewReconstructionCost(target_view, target, std::move(source), x, y));
  }

  const std::shared_ptr<const Image> source;
  const int x;
  const int y;
  const double direction;                 // -1: source_x = x - d_l;  +1: source_x = x + d_r
  const std::vector<double> target_pixel;  // the constant target colour at (x, y)
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_VIEW_RECONSTRUCTION_COST_H_
