// Input validation and the bookkeeping of the loss-landscape experiment: sweep ranges,
// pixels outside the image, the pixel draw, texture tertiles, plot ticks. (The program's
// own flag checks run as CLI tests: experiments/loss_landscape/CMakeLists.txt.)

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>
#include <vector>

#include "src/image/image.h"
#include "src/io/stereo_pair.h"
#include "src/landscape/disparity_sweep.h"
#include "src/landscape/landscape_statistics.h"
#include "src/landscape/loss_curves.h"
#include "src/landscape/neighbourhood.h"
#include "src/plot/line_plot.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LandscapeInputs, SweepHoldsBothEnds) {
  const DisparitySweep s = MakeSweep(0.0, 3.0, 0.1);  // 0.1 * 30 rounds below 3
  EXPECT_EQ(s.count, 31);
  EXPECT_NEAR(s.d_last(), 3.0, 1e-12);
  EXPECT_EQ(MakeSweep(2.0, 10.0, 0.25).count, 33);
  EXPECT_EQ(MakeSweep(2.0, 10.1, 0.25).count, 33);  // the last step that fits
  EXPECT_EQ(s.NearestIndex(1.04), 10);
  EXPECT_EQ(s.NearestIndex(-5.0), 0);
  EXPECT_EQ(s.NearestIndex(99.0), 30);
}

TEST(LandscapeInputs, EmptyOrBadSweepIsRejected) {
  EXPECT_EQ(ErrorOf([] { MakeSweep(10.0, 5.0, 0.25); }),
            "empty disparity range [10, 5] at step 0.25: need d_max >= d_min + 2 * step");
  EXPECT_EQ(ErrorOf([] { MakeSweep(0.0, 0.4, 0.25); }),
            "empty disparity range [0, 0.4] at step 0.25: need d_max >= d_min + 2 * step");
  EXPECT_EQ(ErrorOf([] { MakeSweep(0.0, 10.0, 0.0); }), "disparity step 0 must be positive");
  EXPECT_EQ(ErrorOf([] { MakeSweep(0.0, 10.0, -1.0); }), "disparity step -1 must be positive");
  EXPECT_NE(ErrorOf([] { MakeSweep(0.0, std::nan(""), 0.25); }).find("not finite"), std::string::npos);
  EXPECT_EQ(ErrorOf([] { MakeSweep(0.0, 0.5, 0.25); }), "");
}

TEST(LandscapeInputs, PixelOutsideTheImageIsNamed) {
  EXPECT_EQ(ErrorOf([] { CheckPixelInside(641, 10, 641, 555); }), "pixel (641, 10) is outside the 641x555 image");
  EXPECT_EQ(ErrorOf([] { CheckPixelInside(3, -1, 641, 555); }), "pixel (3, -1) is outside the 641x555 image");
  EXPECT_EQ(ErrorOf([] { CheckPixelInside(640, 554, 641, 555); }), "");
  const Image left = testing::TexturedImage(96, 96, 3, 1);
  const LandscapeImages images = LandscapeImages::FromPair(left, left);
  EXPECT_EQ(ErrorOf([&] { PixelLosses(images, 96, 5); }), "pixel (96, 5) is outside the 96x96 image");
}

TEST(LandscapeInputs, MismatchedOrTinyViewsAreRejected) {
  const Image a = testing::TexturedImage(96, 96, 3, 1), b = testing::TexturedImage(97, 96, 3, 2);
  EXPECT_EQ(ErrorOf([&] { LandscapeImages::FromPair(a, b); }), "left and right views differ in size or channels");
  const Image tiny = testing::TexturedImage(60, 80, 3, 1);
  EXPECT_EQ(ErrorOf([&] { LandscapeImages::FromPair(tiny, tiny); }),
            "views of 60x80 are too small for the multi-scale loss (need at least 72x72)");
}

TEST(LandscapeInputs, CandidatesNeedKnownGtInsideTheSweepAwayFromTheBorder) {
  Image gt(10, 8, 1, 0.0f);
  gt.at(0, 4, 5) = 3.0f;   // kept
  gt.at(0, 4, 6) = 30.0f;  // beyond the sweep
  gt.at(0, 1, 5) = 3.0f;   // inside the border
  gt.at(0, 5, 3) = 2.0f;   // kept
  const std::vector<PixelSite> sites = CandidatePixels(gt, 2, MakeSweep(0.0, 20.0, 0.5));
  ASSERT_EQ(sites.size(), 2u);
  EXPECT_EQ(sites[0].x, 5);
  EXPECT_EQ(sites[0].y, 4);
  EXPECT_EQ(sites[1].x, 3);
  EXPECT_DOUBLE_EQ(sites[1].gt, 2.0);
}

TEST(LandscapeInputs, PixelDrawIsDistinctAndFollowsTheRawMersenneStream) {
  std::vector<PixelSite> candidates;
  for (int i = 0; i < 100; ++i) candidates.push_back({i, 0, 1.0});
  const std::vector<PixelSite> drawn = DrawPixels(candidates, 40, 1);
  std::set<int> seen;
  for (const PixelSite& s : drawn) seen.insert(s.x);
  EXPECT_EQ(seen.size(), 40u);
  // First pick: index 0 + mt19937(1)'s first output % 100; the standard fixes that stream.
  std::mt19937 rng(1);
  EXPECT_EQ(drawn[0].x, static_cast<int>(rng() % 100));
  EXPECT_EQ(DrawPixels(candidates, 40, 1)[5].x, drawn[5].x);
  EXPECT_EQ(ErrorOf([&] { DrawPixels(candidates, 101, 1); }),
            "--pixels 101 exceeds the 100 pixels with known GT inside the sweep and away from the border");
  EXPECT_EQ(ErrorOf([&] { DrawPixels(candidates, 2, 1); }), "--pixels 2 must be at least 3 (one per texture class)");
}

TEST(LandscapeInputs, TertilesSplitByRankIntoEqualThirds) {
  // Values 0..8 shuffled: ranks 0-2 low, 3-5 mid, 6-8 high.
  const std::vector<double> v = {5, 0, 8, 3, 1, 7, 2, 6, 4};
  const std::vector<TextureClass> c = TertileClasses(v);
  const TextureClass expected[] = {kMidTexture,  kLowTexture, kHighTexture, kMidTexture, kLowTexture,
                                   kHighTexture, kLowTexture, kHighTexture, kMidTexture};
  for (size_t i = 0; i < v.size(); ++i) EXPECT_EQ(c[i], expected[i]) << i;
  // Ties still give equal thirds, in index order.
  const std::vector<TextureClass> t = TertileClasses(std::vector<double>(6, 1.0));
  EXPECT_EQ(t[0], kLowTexture);
  EXPECT_EQ(t[1], kLowTexture);
  EXPECT_EQ(t[2], kMidTexture);
  EXPECT_EQ(t[5], kHighTexture);
}

TEST(LandscapeInputs, GradientAndWindowMeasures) {
  // A horizontal ramp I = 0.01 x: central difference 0.01 inside, one-sided 0.005 at the
  // first and last column.
  Image ramp(20, 10, 1);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) ramp.at(0, y, x) = 0.01f * x;
  const Image g = GradientMagnitude(ramp);
  EXPECT_NEAR(g.at(0, 5, 10), 0.01, 1e-6);
  EXPECT_NEAR(g.at(0, 5, 0), 0.005, 1e-6);
  // 3x3 window at the corner (0, 0) clips to 2x2: (0.005 + 0.01) / 2 per row.
  EXPECT_NEAR(WindowMean(g, 0, 0, 3), 0.0075, 1e-6);
  Image gt(20, 10, 1, 0.0f);
  gt.at(0, 5, 10) = 10.0f;
  EXPECT_DOUBLE_EQ(GtRangeInWindow(gt, 10, 5, 5), 0.0);  // one known value: no range
  gt.at(0, 6, 11) = 14.5f;
  EXPECT_DOUBLE_EQ(GtRangeInWindow(gt, 10, 5, 5), 4.5);
  EXPECT_DOUBLE_EQ(GtRangeInWindow(gt, 10, 5, 1), 0.0);
}

TEST(PlotTicks, NiceStepsOfOneTwoFive) {
  // 130 / 6 = 21.7 -> 2.17 x 10 -> step 20.
  EXPECT_EQ(NiceTicks(0.0, 130.0, 6), (std::vector<double>{0, 20, 40, 60, 80, 100, 120}));
  // 0.85 / 5 = 0.17 -> 1.7 x 0.1 -> step 0.2, from 0.2 to 1.0.
  const std::vector<double> t = NiceTicks(0.15, 1.0, 5);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_NEAR(t.front(), 0.2, 1e-12);
  EXPECT_NEAR(t.back(), 1.0, 1e-12);
  // 0.042 / 6 = 0.007 -> 7 x 0.001 -> step 0.01.
  EXPECT_EQ(NiceTicks(-0.002, 0.04, 6).size(), 5u);
  EXPECT_EQ(TickLabel(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(TickLabel(40.0, 20.0), "40");
  EXPECT_EQ(TickLabel(0.05, 0.05), "0.05");
  EXPECT_EQ(TickLabel(-1e-17, 0.1), "0.0");
}

}  // namespace
}  // namespace zdepth
