#ifndef ZDEPTH_COST_FUNCTIONS_ZNCC_PATCH_COST_H_
#define ZDEPTH_COST_FUNCTIONS_ZNCC_PATCH_COST_H_

// Patch matching loss of one pixel (paper, Eq. 3-4), for either view:
//
//   left view:  residual = 1 - (1 + C(I_l(N_{x,y}), I_r(N_{x-d_l,y}))) / 2   in (0, 1]
//   right view: residual = 1 - (1 + C(I_r(N_{x,y}), I_l(N_{x+d_r,y}))) / 2
//
// N_{x,y} is the n x n patch centred at (x, y) of the target view (the view the pixel
// belongs to); every sample of the other (source) view's patch is read at
// (x + i + s d, y + j), s = SampleDirection(view) (-1 left, +1 right), with the shared
// bilinear sampler (one centre disparity, fronto-parallel patch). The paper writes the
// left view; the right view is its mirror, as for Eq. 5 and 7. C is the regularised
// ZNCC of src/image/patch_statistics.h (symmetric in its two patches): a flat patch
// gives C = -1, cost 1, never a NaN. Both images must be single-channel (grey = mean of
// the colour channels).
//
// Parameter: d, the disparity of (x, y) in the target view, in pixels at the images'
// scale (1 value). The residual is the loss itself, not a least-squares residual: sum
// it through ceres::GradientProblem or Problem::Evaluate, or wrap it in SqrtResidual
// (sqrt_residual.h) for a least-squares Problem.

#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "src/image/image.h"
#include "src/image/patch_statistics.h"
#include "src/image/stereo_view.h"

namespace zdepth {

struct ZnccPatchCost {
  // The left view: left patch at (x, y) against the right image at x + i - d_l.
  ZnccPatchCost(std::shared_ptr<const Image> left_grey, std::shared_ptr<const Image> right_grey,
                int x, int y, int patch_size, double epsilon = kZnccEpsilon)
      : ZnccPatchCost(View::kLeft, *left_grey, std::move(right_grey), x, y, patch_size, epsilon) {}

  // target_grey: the view of pixel (x, y); source_grey: the other view, sampled.
  ZnccPatchCost(View target_view, const Image& target_grey, std::shared_ptr<const Image> source_grey,
                int x, int y, int patch_size, double epsilon = kZnccEpsilon)
      : source(std::move(source_grey)),
        x(x),
        y(y),
        patch_size(patch_size),
        epsilon(epsilon),
        direction(SampleDirection(target_view)),
        target_patch(GatherTarget(target_grey, x, y, patch_size)) {
    CHECK_EQ(source->channels, 1) << "ZnccPatchCost needs grey images";
    CHECK_EQ(target_grey.width, source->width);
    CHECK_EQ(target_grey.height, source->height);
  }

  template <typename T>
  bool operator()(const T* const d, T* residual) const {
    T source_patch[kMaxPatchSamples];
    // GatherPatch reads x + i - shift.
    GatherPatch(*source, 0, x, y, patch_size, T(-direction) * d[0], source_patch);
    const ZnccStatistics<T> s =
        ComputeZncc(target_patch.data(), source_patch, patch_size * patch_size, epsilon);
    residual[0] = PatchMatchingLoss(s.zncc);
    return true;
  }

  static ceres::CostFunction* Create(std::shared_ptr<const Image> left_grey,
                                     std::shared_ptr<const Image> right_grey, int x, int y,
                                     int patch_size, double epsilon = kZnccEpsilon) {
    return new ceres::AutoDiffCostFunction<ZnccPatchCost, 1, 1>(
        new ZnccPatchCost(std::move(left_grey), std::move(right_grey), x, y, patch_size, epsilon));
  }

  static ceres::CostFunction* Create(View target_view, const Image& target_grey,
                                     std::shared_ptr<const Image> source_grey, int x, int y,
                                     int patch_size, double epsilon = kZnccEpsilon) {
    return new ceres::AutoDiffCostFunction<ZnccPatchCost, 1, 1>(new ZnccPatchCost(
        target_view, target_grey, std::move(source_grey), x, y, patch_size, epsilon));
  }

  const std::shared_ptr<const Image> source;
  const int x;
  const int y;
  const int patch_size;
  const double epsilon;
  const double direction;                  // -1: samples at x + i - d_l;  +1: x + i + d_r
  const std::vector<double> target_patch;  // the constant target patch, row-major

 private:
  static std::vector<double> GatherTarget(const Image& target, int x, int y, int n) {
    CHECK_EQ(target.channels, 1) << "ZnccPatchCost needs grey images";
    CHECK(n >= 1 && n % 2 == 1 && n <= kMaxPatchSize) << "patch size " << n;
    std::vector<double> patch(n * n);
    GatherPatch(target, 0, x, y, n, 0.0, patch.data());
    return patch;
  }
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_ZNCC_PATCH_COST_H_
