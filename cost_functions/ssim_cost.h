#ifndef ZDEPTH_COST_FUNCTIONS_SSIM_COST_H_
#define ZDEPTH_COST_FUNCTIONS_SSIM_COST_H_

// SSIM appearance loss of one pixel (Godard et al., "Unsupervised Monocular Depth
// Estimation with Left-Right Consistency", CVPR 2017, Eq. 2's SSIM part), for either
// target view:
//
//   residual = (1/C) sum_c clip((1 - SSIM(T_c(N_{x,y}), W_c(N_{x,y}))) / 2, 0, 1)
//   W_c(x', y') = S_c(x' + s d(x', y'), y')       s = -1 left view, +1 right view
//
// N_{x,y}: the 3x3 window centred at the interior pixel (x, y); T: the view the pixel
// belongs to; S: the other view, read with the shared bilinear sampler, each window
// sample at its own pixel's disparity (the same warp as ViewReconstructionCost); SSIM
// with 3x3 means, C1 = 0.01^2, C2 = 0.03^2 (src/image/ssim_window.h).
//
// Parameters: the 9 disparities of the window, d(x + i, y + j) for j = -1, 0, 1 (outer)
// and i = -1, 0, 1, one value each, pixels at the images' scale. The residual is the
// loss itself (see ZnccPatchCost).

#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "src/image/horizontal_sampler.h"
#include "src/image/image.h"
#include "src/image/ssim_window.h"
#include "src/image/stereo_view.h"

namespace zdepth {

struct SsimCost {
  // target: the view of pixel (x, y), 1 <= x <= W - 2, 1 <= y <= H - 2; source: the other view.
  SsimCost(View target_view, const Image& target, std::shared_ptr<const Image> source, int x, int y)
      : source(std::move(source)),
        x(x),
        y(y),
        direction(SampleDirection(target_view)),
        target_windows(GatherTarget(target, x, y)) {
    CHECK_EQ(target.channels, this->source->channels);
    CHECK_EQ(target.width, this->source->width);
    CHECK_EQ(target.height, this->source->height);
  }

  template <typename T>
  bool operator()(const T* const d0, const T* const d1, const T* const d2, const T* const d3,
                  const T* const d4, const T* const d5, const T* const d6, const T* const d7,
                  const T* const d8, T* residual) const {
    const T* const d[kSsimSamples] = {d0, d1, d2, d3, d4, d5, d6, d7, d8};
    T loss(0.0);
    for (int c = 0; c < source->channels; ++c) {
      T warped[kSsimSamples];
      for (int k = 0; k < kSsimSamples; ++k) {
        const int i = k % 3 - kSsimRadius, j = k / 3 - kSsimRadius;
        warped[k] = Sample(*source, c, T(static_cast<double>(x + i)) + T(direction) * d[k][0], y + j);
      }
      loss += SsimLoss(SsimIndex(target_windows.data() + c * kSsimSamples, warped));
    }
    residual[0] = loss / T(static_cast<double>(source->channels));
    return true;
  }

  static ceres::CostFunction* Create(View target_view, const Image& target,
                                     std::shared_ptr<const Image> source, int x, int y) {
    return new ceres::AutoDiffCostFunction<SsimCost, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1>(
        new SsimCost(target_view, target, std::move(source), x, y));
  }

  const std::shared_ptr<const Image> source;
  const int x;
  const int y;
  const double direction;                    // -1: samples at x' - d_l;  +1: x' + d_r
  const std::vector<double> target_windows;  // (C, 9): the constant target window per channel

 private:
  static std::vector<double> GatherTarget(const Image& target, int x, int y) {
    CHECK(x >= kSsimRadius && x < target.width - kSsimRadius && y >= kSsimRadius &&
          y < target.height - kSsimRadius)
        << "SsimCost needs an interior pixel, got (" << x << ", " << y << ")";
    std::vector<double> windows(static_cast<std::size_t>(target.channels) * kSsimSamples);
    for (int c = 0; c < target.channels; ++c)
      for (int k = 0; k < kSsimSamples; ++k)
        windows[c * kSsimSamples + k] = target.at(c, y + k / 3 - kSsimRadius, x + k % 3 - kSsimRadius);
    return windows;
  }
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_SSIM_COST_H_
