#ifndef ZDEPTH_COST_FUNCTIONS_ZNCC_PATCH_COST_H_
#define ZDEPTH_COST_FUNCTIONS_ZNCC_PATCH_COST_H_

// Patch matching loss of one pixel (paper, Eq. 3-4):
//
//   residual = L_PM(x, y) = 1 - (1 + C(I_l(N_{x,y}), I_r(N_{x-d,y}))) / 2   in (0, 1]
//
// N_{x,y} is the n x n patch centred at (x, y); every sample of the right patch is
// read at (x + i - d, y + j) with the shared bilinear sampler (one centre disparity,
// fronto-parallel patch). C is the regularised ZNCC of src/image/patch_statistics.h:
// a flat patch gives C = -1, cost 1, never a NaN. Both images must be single-channel
// (grey = mean of the colour channels).
//
// Parameter: d, the disparity of (x, y) in pixels at the images' scale (1 value).
// The residual is the loss itself, not a least-squares residual: sum it through
// ceres::GradientProblem or Problem::Evaluate, or wrap it in SqrtResidual
// (sqrt_residual.h) for a least-squares Problem.

#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "src/image/image.h"
#include "src/image/patch_statistics.h"

namespace zdepth {

struct ZnccPatchCost {
  ZnccPatchCost(std::shared_ptr<const Image> left_grey, std::shared_ptr<const Image> right_grey,
                int x, int y, int patch_size, double epsilon = kZnccEpsilon)
      : right(std::move(right_grey)),
        x(x),
        y(y),
        patch_size(patch_size),
        epsilon(epsilon),
        left_patch(GatherLeft(*left_grey, x, y, patch_size)) {
    CHECK_EQ(right->channels, 1) << "ZnccPatchCost needs grey images";
    CHECK_EQ(left_grey->width, right->width);
    CHECK_EQ(left_grey->height, right->height);
  }

  template <typename T>
  bool operator()(const T* const d, T* residual) const {
    T right_patch[kMaxPatchSamples];
    GatherPatch(*right, 0, x, y, patch_size, d[0], right_patch);
    const ZnccStatistics<T> s =
        ComputeZncc(left_patch.data(), right_patch, patch_size * patch_size, epsilon);
    residual[0] = PatchMatchingLoss(s.zncc);
    return true;
  }

  static ceres::CostFunction* Create(std::shared_ptr<const Image> left_grey,
                                     std::shared_ptr<const Image> right_grey, int x, int y,
                                     int patch_size, double epsilon = kZnccEpsilon) {
    return new ceres::AutoDiffCostFunction<ZnccPatchCost, 1, 1>(
        new ZnccPatchCost(std::move(left_grey), std::move(right_grey), x, y, patch_size, epsilon));
  }

  const std::shared_ptr<const Image> right;
  const int x;
  const int y;
  const int patch_size;
  const double epsilon;
  const std::vector<double> left_patch;  // the constant left patch, row-major

 private:
  static std::vector<double> GatherLeft(const Image& left, int x, int y, int n) {
    CHECK_EQ(left.channels, 1) << "ZnccPatchCost needs grey images";
    CHECK(n >= 1 && n % 2 == 1 && n <= kMaxPatchSize) << "patch size " << n;
    std::vector<double> patch(n * n);
    GatherPatch(left, 0, x, y, n, 0.0, patch.data());
    return patch;
  }
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_ZNCC_PATCH_COST_H_
