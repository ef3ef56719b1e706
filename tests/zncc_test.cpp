// Value checks of the regularised ZNCC (Eq. 3-4) against figures derived by hand.

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "cost_functions/zncc_patch_cost.h"
#include "src/image/patch_statistics.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

double PatchCost(const std::vector<double>& l, const std::vector<double>& r, double eps) {
  return PatchMatchingLoss(ComputeZncc(l.data(), r.data(), static_cast<int>(l.size()), eps).zncc);
}

std::vector<double> RandomPatch(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> p(n);
  for (double& v : p) v = u(rng);
  return p;
}

double Variance(const std::vector<double>& p) {
  double m = 0, v = 0;
  for (double x : p) m += x;
  m /= p.size();
  for (double x : p) v += (x - m) * (x - m);
  return v / p.size();
}

TEST(Zncc, HandComputedThreeSamples) {
  // a = (-1, 0, 1), b = (-1, 1, 0): cov = 1/3, var_l = var_r = 2/3, C = 1/2, L_PM = 1/4.
  EXPECT_NEAR(PatchCost({1, 2, 3}, {1, 3, 2}, 0.0), 0.25, 1e-12);
}

TEST(Zncc, PatchWithItselfCostsZeroUpToEpsilon) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    const std::vector<double> p = RandomPatch(49, seed);
    // cov = var, so C = (v - eps) / (v + eps) and L_PM = eps / (v + eps).
    const double v = Variance(p);
    EXPECT_NEAR(PatchCost(p, p, kZnccEpsilon), kZnccEpsilon / (v + kZnccEpsilon), 1e-12);
    EXPECT_LT(PatchCost(p, p, kZnccEpsilon), 1e-4);
    EXPECT_NEAR(PatchCost(p, p, 0.0), 0.0, 1e-12);
  }
}

TEST(Zncc, PatchWithItsNegationCostsOne) {
  const std::vector<double> p = RandomPatch(25, 7);
  std::vector<double> neg(p.size());
  for (size_t k = 0; k < p.size(); ++k) neg[k] = 1.0 - p[k];
  EXPECT_NEAR(PatchCost(p, neg, kZnccEpsilon), 1.0, 1e-12);
  EXPECT_NEAR(PatchCost(p, neg, 0.0), 1.0, 1e-12);
}

TEST(Zncc, InvariantToPositiveAffineIntensityChange) {
  const std::vector<double> l = RandomPatch(81, 11), r = RandomPatch(81, 12);
  for (double a : {0.3, 2.0}) {
    for (double b : {-0.2, 0.5}) {
      std::vector<double> r2(r.size());
      for (size_t k = 0; k < r.size(); ++k) r2[k] = a * r[k] + b;
      EXPECT_NEAR(PatchCost(l, r2, 0.0), PatchCost(l, r, 0.0), 1e-12);
      // With the regulariser the change is bounded by eps / var.
      EXPECT_NEAR(PatchCost(l, r2, kZnccEpsilon), PatchCost(l, r, kZnccEpsilon), 1e-4);
    }
  }
}

TEST(Zncc, FlatPatchCostsOneWithoutNaN) {
  const std::vector<double> flat(25, 0.37), textured = RandomPatch(25, 3);
  // C = -eps / (sqrt(delta) + eps): 1 - L_PM = 5e-10 at delta = 1e-30.
  EXPECT_NEAR(PatchCost(flat, flat, kZnccEpsilon), 1.0, 1e-8);
  EXPECT_NEAR(PatchCost(textured, flat, kZnccEpsilon), 1.0, 1e-8);
  EXPECT_NEAR(PatchCost(flat, textured, kZnccEpsilon), 1.0, 1e-8);
  // The derivative through a flat right patch is finite.
  using Jet = ceres::Jet<double, 1>;
  std::vector<Jet> r(25);
  for (int k = 0; k < 25; ++k) r[k] = Jet(0.37, 0);  // every sample moves with d, as on a flat region
  const ZnccStatistics<Jet> s = ComputeZncc(textured.data(), r.data(), 25);
  EXPECT_TRUE(std::isfinite(s.zncc.a));
  EXPECT_TRUE(std::isfinite(s.zncc.v[0]));
}

TEST(Zncc, StaysInsideTheUnitIntervalNearFlat) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> amp(-8.0, -1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double scale = std::pow(10.0, amp(rng));
    std::vector<double> l = RandomPatch(25, trial), r = RandomPatch(25, 1000 + trial);
    for (double& v : l) v = 0.5 + scale * v;
    for (double& v : r) v = 0.5 - scale * v;
    const double cost = PatchCost(l, r, kZnccEpsilon);
    EXPECT_GT(cost, 0.0);
    EXPECT_LE(cost, 1.0);
  }
}

// The trainer's fused ShiftedPatchZncc against GatherPatch + ComputeZncc with a Jet
// shift (forward-mode derivative through the sampler) on textured, near-flat, flat and
// binary patches, at the borders and with samples leaving the image.
TEST(Zncc, ShiftedPatchMatchesGatheredPatchAndJetDerivative) {
  using Jet = ceres::Jet<double, 1>;
  const Image target = testing::StressImage(96, 40, 3);
  Image source = testing::ShiftLeftByDisparity(target, 2);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> noise(-0.02, 0.02), shift(-9.0, 9.0);
  for (float& v : source.data) v += static_cast<float>(noise(rng));
  int compared = 0;
  for (int n : {1, 3, 5, 7, 9, 15}) {
    for (int y : {0, 1, 20, 38, 39}) {
      for (int x = 0; x < 96; x += 5) {
        const double sh = shift(rng);
        double t[kMaxPatchSamples];
        Jet s[kMaxPatchSamples];
        GatherPatch(target, 0, x, y, n, 0.0, t);
        GatherPatch(source, 0, x, y, n, Jet(sh, 0), s);
        const ZnccStatistics<Jet> ref = ComputeZncc(t, s, n * n);
        const ShiftedZncc z = ShiftedPatchZncc(target, source, x, y, n, sh, kZnccEpsilon, true);
        const double tol_v = 1e-12 * std::max(1.0, std::abs(ref.zncc.a));
        const double tol_d = 1e-9 * std::max(1.0, std::abs(ref.zncc.v[0]));
        EXPECT_NEAR(z.stats.zncc, ref.zncc.a, tol_v) << n << " " << x << " " << y;
        EXPECT_NEAR(z.dzncc_dshift, ref.zncc.v[0], tol_d) << n << " " << x << " " << y;
        EXPECT_NEAR(z.stats.var_r, ref.var_r.a, 1e-15);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 6 * 5 * 20);
}

TEST(ZnccPatchCost, MinimumAtTheTrueDisparityOfAShiftedImage) {
  auto left = std::make_shared<const Image>(testing::TexturedImage(64, 32, 1, 4));
  auto right = std::make_shared<const Image>(testing::ShiftLeftByDisparity(*left, 6));
  for (int n : {5, 7, 9, 11}) {
    const ZnccPatchCost cost(left, right, 30, 16, n);
    double best_d = -1, best = 2;
    for (double d = 0; d <= 12; d += 0.25) {
      double r;
      cost(&d, &r);
      if (r < best) best = r, best_d = d;
    }
    EXPECT_DOUBLE_EQ(best_d, 6.0) << "n=" << n;
    EXPECT_LT(best, 1e-3) << "n=" << n;
  }
}

}  // namespace
}  // namespace zdepth
