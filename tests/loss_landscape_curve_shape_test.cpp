// The local-minimum counter, the basin width, the prominence and the argmin of
// src/landscape/curve_shape.h on hand-made curves whose answers follow from their
// formulas, not from the code.

#include "src/landscape/curve_shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "src/landscape/disparity_sweep.h"
#include "src/landscape/landscape_statistics.h"

namespace zdepth {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> Sampled(const DisparitySweep& sweep, const std::function<double(double)>& f) {
  std::vector<double> v(sweep.count);
  for (int i = 0; i < sweep.count; ++i) v[i] = f(sweep.at(i));
  return v;
}

// f(d) = cos(2 pi d) + 0.01 (d - 10.3)^2 on [0.3, 20.3]. f' = -2 pi sin(2 pi d) +
// 0.02 (d - 10.3), and |0.02 (d - 10.3)| <= 0.2 << 2 pi, so f keeps the cosine's shape:
// one minimum near every half-integer m = k + 1/2 inside the range (0.5 .. 19.5: 20
// minima) and one maximum near every integer. Linearising sin around them, a minimum
// moves by -0.02 (m - 10.3) / (4 pi^2) (at most 0.005) and a maximum at integer k by
// +0.02 (k - 10.3) / (4 pi^2). The lowest minimum is the one nearest 10.3: 10.5 - 0.0001.
// Its basin runs from the ridge at 10 - 0.00015 to the ridge at 11 + 0.00035: 1.0005 wide.
// f falls at d = 0.3 (f'(0.3) = -2 pi sin(0.6 pi) - 0.2 < 0), so the first basin runs from
// the sweep's start to the ridge at 1 - 0.0047: 0.6953 wide. f falls again after the
// ridge near 20 down to the end: no minimum there.
const auto kCosineParabola = [](double d) { return std::cos(2 * kPi * d) + 0.01 * (d - 10.3) * (d - 10.3); };

TEST(CurveShape, CosinePlusParabolaHasOneMinimumPerCycle) {
  const DisparitySweep sweep = MakeSweep(0.3, 20.3, 0.01);
  const std::vector<double> f = Sampled(sweep, kCosineParabola);
  EXPECT_EQ(CountStrictLocalMinima(f), 20);
  const std::vector<Basin> basins = FindBasins(f);
  ASSERT_EQ(basins.size(), 20u);
  // Each minimum within 0.005 of its half-integer, found to the nearest 0.01 sample.
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(sweep.at(basins[k].minimum), k + 0.5, 0.011) << k;
  EXPECT_NEAR(sweep.at(ArgMin(f)), 10.4999, 0.006);
}

TEST(CurveShape, CosinePlusParabolaBasinIsOneCycleWide) {
  const DisparitySweep sweep = MakeSweep(0.3, 20.3, 0.01);
  const std::vector<double> f = Sampled(sweep, kCosineParabola);
  // Each ridge is found at the sample nearest it (+-0.005).
  EXPECT_NEAR(BasinWidthAt(f, sweep.NearestIndex(10.5), sweep.step), 1.0005, 0.011);
  EXPECT_NEAR(BasinWidthAt(f, sweep.NearestIndex(10.2), sweep.step), 1.0005, 0.011);
  EXPECT_NEAR(BasinWidthAt(f, sweep.NearestIndex(0.5), sweep.step), 0.6953, 0.011);
  // On a ridge (d = 11) the GT is in no basin's interior.
  const int ridge = FindBasins(f)[10].right;
  EXPECT_NEAR(sweep.at(ridge), 11.0, 0.011);
  EXPECT_DOUBLE_EQ(BasinWidthAt(f, ridge, sweep.step), 0.0);
}

// f(d) = 0.5 (d - 4.3)^2 + 0.2 sin(2 d): f'' = 1 - 0.8 sin(2 d) >= 0.2 > 0, so f is
// strictly convex: exactly one minimum, and the basin is the whole sweep.
TEST(CurveShape, ConvexSinePlusParabolaHasOneMinimumSpanningTheSweep) {
  const DisparitySweep sweep = MakeSweep(0.0, 10.0, 0.05);
  const auto f_of = [](double d) { return 0.5 * (d - 4.3) * (d - 4.3) + 0.2 * std::sin(2 * d); };
  const std::vector<double> f = Sampled(sweep, f_of);
  EXPECT_EQ(CountStrictLocalMinima(f), 1);
  EXPECT_NEAR(BasinWidthAt(f, sweep.NearestIndex(7.0), sweep.step), 10.0, 1e-12);
  // The minimum solves f'(d) = d - 4.3 + 0.4 cos(2 d) = 0; f' is increasing, so bisect.
  double lo = 0.0, hi = 10.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid - 4.3 + 0.4 * std::cos(2 * mid) > 0 ? hi : lo) = mid;
  }
  // A convex curve's smallest sample is one of the two around its minimum.
  EXPECT_NEAR(sweep.at(ArgMin(f)), lo, sweep.step);
}

TEST(CurveShape, PlateauAtTheBottomCountsOnce) {
  const std::vector<double> f = {3, 2, 1, 1, 1, 2, 3};
  EXPECT_EQ(CountStrictLocalMinima(f), 1);
  // The basin runs from sample 0 to sample 6.
  EXPECT_DOUBLE_EQ(BasinWidthAt(f, 3, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(BasinWidthAt(f, 0, 0.5), 0.0);  // an end is never interior
  EXPECT_EQ(ArgMin(f), 2);                          // the first sample of the plateau
}

TEST(CurveShape, PlateauOnARidgeBelongsToNeitherBasin) {
  const std::vector<double> f = {2, 1, 2, 2, 2, 1, 2};
  const std::vector<Basin> basins = FindBasins(f);
  ASSERT_EQ(basins.size(), 2u);
  EXPECT_EQ(basins[0].left, 0);
  EXPECT_EQ(basins[0].right, 2);  // first sample of the ridge plateau
  EXPECT_EQ(basins[1].left, 4);   // last sample of the ridge plateau
  EXPECT_EQ(basins[1].right, 6);
  EXPECT_DOUBLE_EQ(BasinWidthAt(f, 1, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(BasinWidthAt(f, 5, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(BasinWidthAt(f, 3, 1.0), 0.0);
}

TEST(CurveShape, EndsOfTheSweepAreNotMinima) {
  EXPECT_EQ(CountStrictLocalMinima({1, 2, 3, 4}), 0);
  EXPECT_EQ(CountStrictLocalMinima({4, 3, 2, 1}), 0);
  EXPECT_EQ(CountStrictLocalMinima({1, 2, 1}), 0);
  EXPECT_EQ(CountStrictLocalMinima({2, 1, 2}), 1);
  EXPECT_DOUBLE_EQ(BasinWidthAt({4, 3, 2, 1}, 2, 1.0), 0.0);
}

TEST(CurveShape, ConstantCurveWithRoundingJitterHasNoMinimum) {
  // A texture-less patch's ZNCC wobbles by ~1e-11; below the 1e-9 tolerance it is flat.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1e-11, 1e-11);
  std::vector<double> f(400);
  for (double& v : f) v = 1.0 + jitter(rng);
  EXPECT_EQ(CountStrictLocalMinima(f), 0);
  EXPECT_DOUBLE_EQ(BasinWidthAt(f, 200, 0.25), 0.0);
  // The same wobble at 1e-6 is resolved: a strict minimum wherever it dips.
  for (double& v : f) v = 1.0 + 1e5 * jitter(rng);
  EXPECT_GT(CountStrictLocalMinima(f), 50);
}

TEST(CurveShape, ProminenceIsTheLowerRidgeAboveTheMinimum) {
  const std::vector<double> f = {0.0, 1.0, 0.95, 0.8, 0.0};
  const std::vector<Basin> basins = FindBasins(f);
  ASSERT_EQ(basins.size(), 0u);  // falls to the end: no interior minimum
  const std::vector<double> g = {0.5, 1.0, 0.95, 1.2, 0.0};
  ASSERT_EQ(FindBasins(g).size(), 1u);
  EXPECT_NEAR(Prominence(g, FindBasins(g)[0]), 0.05, 1e-12);  // min(1.0, 1.2) - 0.95
}

// The triangle wave |d - round(d)| has V-shaped minima (value 0) at the integers, like a
// loss read through linear interpolation, and crests (0.5) at the half-integers.
TEST(CurveShape, AnalyseCurveCountsIntegerAndProminentMinima) {
  const DisparitySweep sweep = MakeSweep(0.5, 5.5, 0.25);
  const std::vector<double> f = Sampled(sweep, [](double d) { return std::abs(d - std::round(d)); });
  const CurveShape s = AnalyseCurve(f, sweep, 3.0);
  EXPECT_EQ(s.local_minima, 5);
  EXPECT_EQ(s.integer_minima, 5);
  EXPECT_EQ(s.prominent_minima, 5);        // prominence 0.5 = the whole range
  EXPECT_NEAR(s.basin_width, 1.0, 1e-12);  // from the crest at 2.5 to the crest at 3.5
  EXPECT_NEAR(s.argmin_error, 2.0, 1e-12); // the first of the equal minima is d = 1
  // The same samples labelled a quarter pixel earlier put every minimum at k - 0.25.
  EXPECT_EQ(AnalyseCurve(f, MakeSweep(0.25, 5.25, 0.25), 3.0).integer_minima, 0);

  std::vector<double> shallow = {0.0, 1.0, 0.95, 1.0, 0.5, 0.2};
  const DisparitySweep six = MakeSweep(0.0, 5.0, 1.0);
  const CurveShape t = AnalyseCurve(shallow, six, 2.0);
  EXPECT_EQ(t.local_minima, 1);
  EXPECT_EQ(t.prominent_minima, 0);  // 0.05 below its ridges, range 1.0
}

}  // namespace
}  // namespace zdepth
