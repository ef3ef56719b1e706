// Godard-style augmentation (src/data/augmentation.h):
// - the flip-swap keeps the stereo geometry: on a pair rendered from a slanted plane with a
//   known left disparity d_l(x) = a + b x (right disparity d_r(x) = (a + b x) / (1 - b),
//   derived below), the swapped pair's left view is reproduced from its right view by the
//   mirrored right-view disparity, and not by the mirrored left one;
// - the photometric change uses one draw for both views and equals clip(b c_k I^g, 0, 1);
// - draws are deterministic for a seed, take each branch about half of the time and stay in
//   their ranges.

#include "src/data/augmentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "src/image/horizontal_sampler.h"

namespace zdepth {
namespace {

// Smooth texture T(u) of the surface coordinate u, the same in every row and channel
// up to a per-row and per-channel phase.
double Texture(double u, int y, int c) { return 0.5 + 0.2 * std::sin(0.21 * u + 0.3 * y + c) + 0.1 * std::sin(0.047 * u); }

// The right view sees T at u = x_r; a left pixel x_l has disparity d_l = a + b x_l and lands at
// x_r = x_l - d_l, so L(x_l) = T(x_l - a - b x_l). Inverting x_r = (1 - b) x_l - a gives the
// right view's disparity d_r(x_r) = x_l - x_r = (a + b x_r) / (1 - b).
constexpr int kW = 96, kH = 8;
constexpr double kA = 6.0, kB = 0.05;

struct PlanePair {
  Image left{kW, kH, 3}, right{kW, kH, 3}, disparity_left{kW, kH, 1}, disparity_right{kW, kH, 1};
};

PlanePair MakePlanePair() {
  PlanePair p;
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        p.right.at(c, y, x) = static_cast<float>(Texture(x, y, c));
        p.left.at(c, y, x) = static_cast<float>(Texture(x - kA - kB * x, y, c));
      }
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      p.disparity_left.at(0, y, x) = static_cast<float>(kA + kB * x);
      p.disparity_right.at(0, y, x) = static_cast<float>((kA + kB * x) / (1.0 - kB));
    }
  return p;
}

// max |L(x) - R(x - d(x))| over the pixels whose sample stays 2 px inside the right view.
double WarpError(const Image& left, const Image& right, const Image& disparity) {
  double worst = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const double xr = x - disparity.at(0, y, x);
        if (xr < 2 || xr > kW - 3) continue;
        worst = std::max(worst, std::abs(left.at(c, y, x) - SampleRow(right.row(c, y), kW, xr)));
      }
  return worst;
}

TEST(FlipSwap, TheSwappedPairsDisparityIsTheMirroredRightViewDisparity) {
  PlanePair p = MakePlanePair();
  ASSERT_LT(WarpError(p.left, p.right, p.disparity_left), 2e-3);  // the rendering is right
  Image left = p.left, right = p.right;
  FlipSwap(&left, &right);
  Image mirrored_right_disparity = p.disparity_right, mirrored_left_disparity = p.disparity_left;
  MirrorHorizontally(&mirrored_right_disparity);
  MirrorHorizontally(&mirrored_left_disparity);
  EXPECT_LT(WarpError(left, right, mirrored_right_disparity), 2e-3);
  // The wrong GT (the left view's, mirrored) does not explain the new pair.
  EXPECT_GT(WarpError(left, right, mirrored_left_disparity), 2e-2);
  // Disparities stay positive: the new left view still sees its match at x - d.
  EXPECT_GT(mirrored_right_disparity.at(0, 0, 0), 0.0f);
  // left' is the mirrored right view.
  EXPECT_EQ(left.at(1, 3, 0), p.right.at(1, 3, kW - 1));
  EXPECT_EQ(right.at(2, 5, 10), p.left.at(2, 5, kW - 11));
}

TEST(FlipSwap, RejectsViewsOfDifferentSizes) {
  Image a(8, 4, 3), b(9, 4, 3);
  EXPECT_THROW(FlipSwap(&a, &b), std::invalid_argument);
}

TEST(Photometric, BothViewsGetTheSameDrawAndTheClosedForm) {
  AugmentationDraw d;
  d.colour = true;
  d.gamma = 1.1;
  d.brightness = 1.7;
  d.colour_factor = {0.9, 1.15, 0.85};
  Image left(4, 2, 3), right(4, 2, 3);
  for (std::size_t i = 0; i < left.data.size(); ++i) left.data[i] = right.data[i] = 0.1f * (i % 10);
  Augment(d, &left, &right);
  EXPECT_EQ(left.data, right.data);
  for (int c = 0; c < 3; ++c)
    for (int x = 0; x < 4; ++x) {
      const double v = 0.1 * ((c * 8 + x) % 10);
      const double expected = std::min(1.0, 1.7 * d.colour_factor[c] * std::pow(v, 1.1));
      EXPECT_NEAR(left.at(c, 0, x), expected, 1e-6) << c << " " << x;
    }
  // 0.9^1.1 * 1.7 * 1.15 > 1: clipped to 1.
  Image bright(1, 1, 3, 0.9f);
  ApplyPhotometric(d, &bright);
  EXPECT_EQ(bright.at(1, 0, 0), 1.0f);
}

TEST(AugmentationDraws, AreDeterministicForASeedAndInTheirRanges) {
  const AugmentationOptions o;
  std::mt19937_64 a(42), b(42), c(43);
  int flips = 0, colours = 0, differ = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const AugmentationDraw da = DrawAugmentation(o, &a), db = DrawAugmentation(o, &b), dc = DrawAugmentation(o, &c);
    ASSERT_EQ(da.flip_swap, db.flip_swap);
    ASSERT_EQ(da.gamma, db.gamma);
    ASSERT_EQ(da.colour_factor, db.colour_factor);
    differ += da.gamma != dc.gamma || da.flip_swap != dc.flip_swap;
    flips += da.flip_swap;
    colours += da.colour;
    if (da.colour) {
      EXPECT_GE(da.gamma, 0.8);
      EXPECT_LT(da.gamma, 1.2);
      EXPECT_GE(da.brightness, 0.5);
      EXPECT_LT(da.brightness, 2.0);
      for (double f : da.colour_factor) {
        EXPECT_GE(f, 0.8);
        EXPECT_LT(f, 1.2);
      }
    } else {
      EXPECT_EQ(da.gamma, 1.0);  // no photometric change when not drawn
    }
  }
  EXPECT_GT(differ, n / 2);
  // p = 0.5 each: 4000 draws, 5 standard deviations (~158) either side of 2000.
  EXPECT_NEAR(flips, n / 2, 160);
  EXPECT_NEAR(colours, n / 2, 160);
}

TEST(AugmentationDraws, TheUniformUsesTheTop53Bits) {
  std::mt19937_64 g(7), h(7);
  const std::uint64_t raw = h();
  EXPECT_EQ(UniformUnit(&g), static_cast<double>(raw >> 11) / 9007199254740992.0);
}

}  // namespace
}  // namespace zdepth
