// ceres::GradientChecker on every functor of cost_functions/ at >= 100 random points
// each (sub-pixel positions, near-flat and flat patches, high contrast, the image
// border), and the proof that the same check rejects a functor whose derivative is off.

#include <gtest/gtest.h>

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "cost_functions/confidence_cost.h"
#include "cost_functions/edge_aware_smoothness_cost.h"
#include "cost_functions/lr_consistency_cost.h"
#include "cost_functions/photometric_l1_cost.h"
#include "cost_functions/ssim_cost.h"
#include "cost_functions/sqrt_residual.h"
#include "cost_functions/view_reconstruction_cost.h"
#include "cost_functions/zncc_patch_cost.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

constexpr int kPointsPerFunctor = 120;
constexpr double kRelativePrecision = 1e-6;
constexpr int kWidth = 96, kHeight = 40, kBand = kWidth / 4;

// Wraps a correct cost function and scales its Jacobians: a derivative that is off.
class OffDerivative : public ceres::CostFunction {
 public:
  OffDerivative(std::unique_ptr<ceres::CostFunction> inner, double factor)
      : inner_(std::move(inner)), factor_(factor) {
    *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
    set_num_residuals(inner_->num_residuals());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!inner_->Evaluate(parameters, residuals, jacobians)) return false;
    if (jacobians == nullptr) return true;
    for (size_t b = 0; b < parameter_block_sizes().size(); ++b) {
      if (jacobians[b] == nullptr) continue;
      for (int i = 0; i < num_residuals() * parameter_block_sizes()[b]; ++i) jacobians[b][i] *= factor_;
    }
    return true;
  }

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  const double factor_;
};

const std::vector<const ceres::Manifold*>* const kNoManifolds = nullptr;

struct Point {
  std::unique_ptr<ceres::CostFunction> cost;
  std::vector<double> parameters;  // one value per parameter block
  int x = 0, y = 0;                 // the pixel, for failure messages
};

struct Tally {
  int probed = 0, passed = 0;
  int with_derivative = 0, off_rejected = 0;  // the off-derivative twin, where J != 0
};

// GradientChecker's relative error has no floor: where both derivatives are below
// kNegligible (e.g. a border patch whose unclamped samples all sit on flat pixels, with
// J ~ 1e-13 left by cancellation) it compares rounding noise with rounding noise. Such a
// point passes if the two agree in absolute terms.
constexpr double kNegligible = 1e-10;
bool Negligible(const ceres::GradientChecker::ProbeResults& results) {
  for (size_t b = 0; b < results.jacobians.size(); ++b) {
    const auto& user = results.jacobians[b];
    const auto& numeric = results.numeric_jacobians[b];
    for (int i = 0; i < user.size(); ++i) {
      if (std::abs(user.data()[i]) > kNegligible || std::abs(numeric.data()[i]) > kNegligible) return false;
    }
  }
  return true;
}

// For functors with many parameter blocks (SsimCost: 9) one entry can be orders of
// magnitude below the others, where Ridders' ~1e-12 absolute error exceeds the per-entry
// relative bound: such a point passes if every entry agrees to kRelativePrecision of the
// Jacobian's largest entry. The off-derivative twin is judged by the same rule (its
// largest entry is off by 1%).
bool WithinJacobianScale(const ceres::GradientChecker::ProbeResults& results) {
  double scale = 0.0, error = 0.0;
  for (size_t b = 0; b < results.jacobians.size(); ++b) {
    const auto& user = results.jacobians[b];
    const auto& numeric = results.numeric_jacobians[b];
    for (int i = 0; i < user.size(); ++i) {
      scale = std::max({scale, std::abs(user.data()[i]), std::abs(numeric.data()[i])});
      error = std::max(error, std::abs(user.data()[i] - numeric.data()[i]));
    }
  }
  return error <= kRelativePrecision * scale;
}

Tally CheckAll(const std::function<Point(int, std::mt19937&)>& make_point, unsigned seed,
               bool jacobian_scale_floor = false) {
  std::mt19937 rng(seed);
  Tally t;
  // GradientChecker differentiates with Ridders' extrapolation, whose default first step
  // (1% of the parameter) would straddle the sampler's kinks at pixel centres; 1e-4 keeps
  // every probe inside one linear piece (the points stay >= 0.05 px from a kink).
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-4;
  for (int k = 0; k < kPointsPerFunctor; ++k) {
    Point p = make_point(k, rng);
    std::vector<const double*> blocks;
    for (const double& v : p.parameters) blocks.push_back(&v);
    ceres::GradientChecker::ProbeResults results;
    const ceres::GradientChecker checker(p.cost.get(), kNoManifolds, numeric);
    const bool ok = checker.Probe(blocks.data(), kRelativePrecision, &results) || Negligible(results) ||
                    (jacobian_scale_floor && WithinJacobianScale(results));
    ++t.probed;
    t.passed += ok;
    EXPECT_TRUE(ok) << "point " << k << " at (" << p.x << ", " << p.y << "):\n" << results.error_log;
    EXPECT_TRUE(std::isfinite(results.residuals(0)));

    bool nonzero = false;
    for (const auto& j : results.jacobians)
      for (int i = 0; i < j.size(); ++i) nonzero |= std::abs(j.data()[i]) > 1e-8;
    if (!nonzero) continue;
    ++t.with_derivative;
    OffDerivative off(std::move(p.cost), 1.01);
    const ceres::GradientChecker off_checker(&off, kNoManifolds, numeric);
    const bool off_ok = off_checker.Probe(blocks.data(), kRelativePrecision, &results) ||
                        (jacobian_scale_floor && WithinJacobianScale(results));
    t.off_rejected += !off_ok;
  }
  return t;
}

void ExpectAllPassAndOffCaught(const Tally& t) {
  EXPECT_EQ(t.passed, t.probed);
  EXPECT_GE(t.with_derivative, kPointsPerFunctor / 3);  // flat bands and clamped samples have J = 0
  EXPECT_EQ(t.off_rejected, t.with_derivative);
}

// A disparity whose fractional part keeps every sample >= 0.05 px from a pixel centre,
// where the bilinear sampler has a kink the finite differences would straddle.
double SubPixel(std::mt19937& rng, int lo, int hi) {
  std::uniform_int_distribution<int> whole(lo, hi);
  std::uniform_real_distribution<double> frac(0.05, 0.95);
  return whole(rng) + frac(rng);
}

// Pixel and disparity for category k % 4: textured, near-flat / flat, high contrast,
// border (pixel at the edge, samples leaving the image).
struct Pick {
  int x, y;
  double d;
};

Pick PickPixel(int k, std::mt19937& rng) {
  Pick p;
  int* x = &p.x;
  int* y = &p.y;
  double* d = &p.d;
  std::uniform_int_distribution<int> row(3, kHeight - 4), edge_row(0, 2);
  switch (k % 4) {
    case 0: *x = std::uniform_int_distribution<int>(12, kBand - 1)(rng); *y = row(rng); *d = SubPixel(rng, 0, 8); break;
    case 1: *x = std::uniform_int_distribution<int>(kBand + 10, 3 * kBand - 6)(rng); *y = row(rng); *d = SubPixel(rng, 0, 4); break;
    case 2: *x = std::uniform_int_distribution<int>(3 * kBand + 8, kWidth - 6)(rng); *y = row(rng); *d = SubPixel(rng, 0, 5); break;
    default: {
      const bool left_edge = (k / 4) % 2 == 0;
      *x = left_edge ? std::uniform_int_distribution<int>(0, 3)(rng) : kWidth - 1 - edge_row(rng);
      *y = (k / 8) % 2 ? edge_row(rng) : kHeight - 1 - edge_row(rng);
      *d = left_edge ? SubPixel(rng, 1, 6) : SubPixel(rng, -6, -1);  // samples beyond the edge
    }
  }
  return p;
}

class CostFunctionGradients : public ::testing::Test {
 protected:
  void SetUp() override {
    const Image left = testing::StressImage(kWidth, kHeight, 17);
    Image right = testing::ShiftLeftByDisparity(left, 3);
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> noise(-0.01, 0.01);
    for (int x = 0; x < kBand; ++x)  // keep the flat bands flat, perturb the textured one
      for (int y = 0; y < kHeight; ++y) right.at(0, y, x) += static_cast<float>(noise(rng));
    left_grey_ = std::make_shared<const Image>(left);
    right_grey_ = std::make_shared<const Image>(right);
    Image colour(kWidth, kHeight, 3), colour_r(kWidth, kHeight, 3);
    for (int c = 0; c < 3; ++c)
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
          colour.at(c, y, x) = std::min(1.0f, left.at(0, y, x) * (0.7f + 0.15f * c));
          colour_r.at(c, y, x) = std::min(1.0f, right.at(0, y, x) * (0.7f + 0.15f * c));
        }
    left_rgb_ = std::make_shared<const Image>(colour);
    right_rgb_ = std::make_shared<const Image>(colour_r);
  }
  std::shared_ptr<const Image> left_grey_, right_grey_, left_rgb_, right_rgb_;
};

TEST_F(CostFunctionGradients, ZnccPatchCostAtEveryPatchSize) {
  for (int n : {5, 7, 9, 11}) {
    SCOPED_TRACE("patch size " + std::to_string(n));
    ExpectAllPassAndOffCaught(CheckAll(
        [&](int k, std::mt19937& rng) {
          auto [x, y, d] = PickPixel(k, rng);
          return Point{std::unique_ptr<ceres::CostFunction>(
                           ZnccPatchCost::Create(left_grey_, right_grey_, x, y, n)),
                       {d}, x, y};
        },
        100 + n));
  }
}

// The right view: the right patch at (x, y) against the left image at x + i + d_r.
TEST_F(CostFunctionGradients, ZnccPatchCostRightViewAtEveryPatchSize) {
  for (int n : {5, 7, 9, 11}) {
    SCOPED_TRACE("patch size " + std::to_string(n));
    ExpectAllPassAndOffCaught(CheckAll(
        [&](int k, std::mt19937& rng) {
          auto [x, y, d] = PickPixel(k, rng);
          d = -d;  // the right view samples x + d_r: mirror the border case's sign
          return Point{std::unique_ptr<ceres::CostFunction>(
                           ZnccPatchCost::Create(View::kRight, *right_grey_, left_grey_, x, y, n)),
                       {d}, x, y};
        },
        200 + n));
  }
}

TEST_F(CostFunctionGradients, ConfidenceCost) {
  ExpectAllPassAndOffCaught(CheckAll(
      [&](int, std::mt19937& rng) {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const double target = u(rng);
        double p = u(rng);
        if (std::abs(p - (1.0 - target)) < 1e-3) p += 0.01;  // |.| has its kink there
        return Point{std::unique_ptr<ceres::CostFunction>(ConfidenceCost::Create(target)), {p}, 0, 0};
      },
      11));
}

TEST_F(CostFunctionGradients, PhotometricL1Cost) {
  ExpectAllPassAndOffCaught(CheckAll(
      [&](int k, std::mt19937& rng) {
        auto [x, y, d] = PickPixel(k, rng);
        return Point{std::unique_ptr<ceres::CostFunction>(
                         PhotometricL1Cost::Create(*left_rgb_, right_rgb_, x, y)),
                     {d}, x, y};
      },
      2));
}

TEST_F(CostFunctionGradients, ViewReconstructionCostBothViews) {
  for (View view : {View::kLeft, View::kRight}) {
    ExpectAllPassAndOffCaught(CheckAll(
        [&](int k, std::mt19937& rng) {
          auto [x, y, d] = PickPixel(k, rng);
          // The right view samples x + d_r: mirror the border case's sign.
          if (view == View::kRight) d = -d;
          const auto& target = view == View::kLeft ? left_rgb_ : right_rgb_;
          const auto& source = view == View::kLeft ? right_rgb_ : left_rgb_;
          return Point{std::unique_ptr<ceres::CostFunction>(
                           ViewReconstructionCost::Create(view, *target, source, x, y)),
                       {d}, x, y};
        },
        view == View::kLeft ? 3 : 4));
  }
}

// The 9 window disparities: the pick's whole part plus a sub-pixel offset each, so every
// sample keeps its own kink distance; the pixel moved inside, where a window exists.
TEST_F(CostFunctionGradients, SsimCostBothViews) {
  for (View view : {View::kLeft, View::kRight}) {
    ExpectAllPassAndOffCaught(CheckAll(
        [&](int k, std::mt19937& rng) {
          auto [x, y, d] = PickPixel(k, rng);
          if (view == View::kRight) d = -d;
          x = std::min(std::max(x, 1), kWidth - 2);
          y = std::min(std::max(y, 1), kHeight - 2);
          const int whole = static_cast<int>(std::floor(d));
          std::vector<double> window(9);
          for (double& v : window) v = SubPixel(rng, whole - 1, whole);
          const auto& target = view == View::kLeft ? left_rgb_ : right_rgb_;
          const auto& source = view == View::kLeft ? right_rgb_ : left_rgb_;
          return Point{std::unique_ptr<ceres::CostFunction>(SsimCost::Create(view, *target, source, x, y)),
                       window, x, y};
        },
        view == View::kLeft ? 11 : 12, /*jacobian_scale_floor=*/true));
  }
}

TEST_F(CostFunctionGradients, EdgeAwareSmoothnessCostBothAxes) {
  for (Axis axis : {Axis::kX, Axis::kY}) {
    ExpectAllPassAndOffCaught(CheckAll(
        [&](int k, std::mt19937& rng) {
          auto [x, y, d] = PickPixel(k, rng);
          if (axis == Axis::kX) x = std::min(x, kWidth - 2);
          if (axis == Axis::kY) y = std::min(y, kHeight - 2);
          std::uniform_real_distribution<double> step(-3.0, 3.0);
          double next = d + step(rng);
          if (std::abs(next - d) < 1e-3) next += 0.5;  // |.| has its kink at equality
          return Point{std::unique_ptr<ceres::CostFunction>(
                           EdgeAwareSmoothnessCost::Create(*left_rgb_, x, y, axis)),
                       {d, next}, x, y};
        },
        axis == Axis::kX ? 5 : 6));
  }
}

TEST_F(CostFunctionGradients, LrConsistencyCostBothViews) {
  for (double direction : {-1.0, 1.0}) {
    ExpectAllPassAndOffCaught(CheckAll(
        [&](int k, std::mt19937& rng) {
          auto [x, y, d] = PickPixel(k, rng);
          if (direction > 0) d = -d;
          std::uniform_real_distribution<double> other(0.0, 10.0);
          double o0 = other(rng), o1 = other(rng);
          if (std::abs(o0 - d) < 0.05) o0 += 0.3;  // away from |.|'s kink
          if (std::abs(o1 - d) < 0.05) o1 += 0.3;
          return Point{std::unique_ptr<ceres::CostFunction>(
                           LrConsistencyCost::Create(x, kWidth, d, direction)),
                       {d, o0, o1}, x, y};
        },
        direction < 0 ? 7 : 8));
  }
}

TEST_F(CostFunctionGradients, SqrtResidualOfEachFunctorKind) {
  ExpectAllPassAndOffCaught(CheckAll(
      [&](int k, std::mt19937& rng) {
        auto [x, y, d] = PickPixel(k, rng);
        using Wrapped = SqrtResidual<ZnccPatchCost>;
        return Point{std::unique_ptr<ceres::CostFunction>(new ceres::AutoDiffCostFunction<Wrapped, 1, 1>(
                         new Wrapped(ZnccPatchCost(left_grey_, right_grey_, x, y, 7), 0.5, 1e-6))),
                     {d}, x, y};
      },
      9));
  ExpectAllPassAndOffCaught(CheckAll(
      [&](int k, std::mt19937& rng) {
        auto [x, y, d] = PickPixel(k, rng);
        using Wrapped = SqrtResidual<LrConsistencyCost>;
        const LrConsistencyCost lr(x, kWidth, LrConsistencyCost::TapFor(x, kWidth, d, -1.0), -1.0);
        return Point{std::unique_ptr<ceres::CostFunction>(new ceres::AutoDiffCostFunction<Wrapped, 1, 1, 1, 1>(
                         new Wrapped(lr, 1.0, 1e-6))),
                     {d, d + 2.5, d - 1.5}, x, y};
      },
      10));
}

// The sqrt form keeps Ceres' cost 1/2 r^2 equal to w * loss + eps.
TEST_F(CostFunctionGradients, SqrtResidualHalfSquareIsTheWeightedLoss) {
  const ZnccPatchCost zncc(left_grey_, right_grey_, 10, 20, 5);
  const SqrtResidual<ZnccPatchCost> wrapped(zncc, 0.5, 1e-6);
  const double d = 2.3;
  double loss, r;
  zncc(&d, &loss);
  wrapped(&d, &r);
  EXPECT_NEAR(0.5 * r * r, 0.5 * loss + 1e-6, 1e-12);
}

}  // namespace
}  // namespace zdepth
