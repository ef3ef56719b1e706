// The six landscape losses (src/landscape/loss_curves.h) on synthetic pairs made here:
// a textured pair with a known constant disparity (every loss's global minimum must be
// at it) and a texture-less pair (ZNCC must give cost 1, never NaN, and a flat curve).

#include "src/landscape/loss_curves.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "src/landscape/curve_shape.h"
#include "src/landscape/landscape_statistics.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

// 192 = 8 * 24, so every pyramid level halves exactly and the true disparity 8 becomes
// 4, 2, 1 on levels 1..3: whole 2x2 blocks shift, so the shifted pair stays an exactly
// shifted pair on every level (away from the right border, where the shift repeats the
// edge column).
constexpr int kWidth = 192, kHeight = 96, kTrueDisparity = 8;

LandscapeImages ShiftedPair() {
  const Image left = testing::TexturedImage(kWidth, kHeight, 3, 17);
  return LandscapeImages::FromPair(left, testing::ShiftLeftByDisparity(left, kTrueDisparity));
}

TEST(LossLandscape, EveryLossHasItsGlobalMinimumAtTheTrueDisparity) {
  const LandscapeImages images = ShiftedPair();
  const DisparitySweep sweep = MakeSweep(0.0, 24.0, 0.25);
  // Pixels where even the coarsest patch (9 px at 1/8 = 72 px) reads no clamped column
  // of the right view's shifted-in edge.
  for (int y : {20, 48, 75}) {
    for (int x : {40, 64, 100}) {
      const LossCurves curves = EvaluateCurves(images, x, y, sweep);
      for (int l = 0; l < kNumLosses; ++l) {
        EXPECT_DOUBLE_EQ(sweep.at(ArgMin(curves[l])), kTrueDisparity)
            << LossNames()[l] << " at (" << x << ", " << y << ")";
      }
      const int at_truth = sweep.NearestIndex(kTrueDisparity);
      // At the true disparity the right samples equal the left ones: L1 is exactly 0 and
      // every ZNCC is eps / (var + eps), below 0.01 for any patch whose intensity standard
      // deviation exceeds 0.01 (var > 1e-4), as this texture's do; a wrong match costs ~0.1-0.5.
      EXPECT_EQ(curves[kL1][at_truth], 0.0);
      for (int l = kZncc5; l <= kZnccMultiScale; ++l) EXPECT_LT(curves[l][at_truth], 1e-2) << LossNames()[l];
    }
  }
}

TEST(LossLandscape, TexturelessRegionGivesZnccCostOneWithoutNaN) {
  // Both views one flat grey: no patch has any variance, at any level or disparity.
  const Image flat(kWidth, kHeight, 3, 0.45f);
  const LandscapeImages images = LandscapeImages::FromPair(flat, flat);
  const DisparitySweep sweep = MakeSweep(0.0, 30.0, 0.25);
  const LossCurves curves = EvaluateCurves(images, 96, 48, sweep);
  for (int l = kZncc5; l <= kZnccMultiScale; ++l) {
    for (double v : curves[l]) {
      ASSERT_TRUE(std::isfinite(v)) << LossNames()[l];
      // C = -eps / (sqrt(delta) + eps) = -1 + 1e-9: L_PM = 1 - 5e-10.
      EXPECT_NEAR(v, 1.0, 1e-8) << LossNames()[l];
    }
    EXPECT_EQ(CountStrictLocalMinima(curves[l]), 0) << LossNames()[l];
  }
  for (double v : curves[kL1]) EXPECT_NEAR(v, 0.0, 1e-7);
}

TEST(LossLandscape, TexturelessPatchInsideATexturedImage) {
  // A flat 40 x 40 square in both views: patches inside it are texture-less although
  // the rest of the image is textured.
  Image left = testing::TexturedImage(kWidth, kHeight, 3, 5);
  for (int c = 0; c < 3; ++c)
    for (int y = 28; y < 68; ++y)
      for (int x = 60; x < 140; ++x) left.at(c, y, x) = 0.3f;
  const Image right = testing::ShiftLeftByDisparity(left, kTrueDisparity);
  const LandscapeImages images = LandscapeImages::FromPair(left, right);
  // The left 11 x 11 patch at (100, 48) lies inside the flat square.
  const DisparitySweep sweep = MakeSweep(0.0, 24.0, 0.25);
  const LossCurves curves = EvaluateCurves(images, 100, 48, sweep);
  for (int l = kZncc5; l <= kZncc11; ++l) {
    for (double v : curves[l]) {
      ASSERT_TRUE(std::isfinite(v));
      EXPECT_NEAR(v, 1.0, 1e-8) << LossNames()[l];
    }
  }
  // Levels 1 and 2 (patches of 10 and 28 px at full size) still see only the square, but
  // level 3 (9 px at 1/8: rows 16..87) reaches the texture around it: zncc_ms, the
  // multi-scale loss, still finds the true disparity.
  EXPECT_DOUBLE_EQ(sweep.at(ArgMin(curves[kZnccMultiScale])), kTrueDisparity);
}

TEST(LossLandscape, MapToLevelReadsTheCoarsePixelHoldingTheCentre) {
  const Image level0(641, 555, 1), level1(320, 277, 1), level3(80, 69, 1);
  // x_k = floor((x + 0.5) W_k / W_0): (0.5 * 320 / 641) = 0.25 -> 0; 3.5 * 0.4992 = 1.75 -> 1;
  // 640.5 * 0.4992 = 319.75 -> 319 (last column); y: 554.5 * 277 / 555 = 276.75 -> 276.
  EXPECT_EQ(MapToLevel(0, 0, level0, level1).x, 0);
  EXPECT_EQ(MapToLevel(3, 0, level0, level1).x, 1);
  EXPECT_EQ(MapToLevel(640, 554, level0, level1).x, 319);
  EXPECT_EQ(MapToLevel(640, 554, level0, level1).y, 276);
  // 300.5 * 80 / 641 = 37.50 -> 37; 200.5 * 69 / 555 = 24.93 -> 24.
  const LevelPixel p = MapToLevel(300, 200, level0, level3);
  EXPECT_EQ(p.x, 37);
  EXPECT_EQ(p.y, 24);
  EXPECT_DOUBLE_EQ(p.disparity_scale, 80.0 / 641.0);
}

TEST(LossLandscape, StatisticsOfTheShiftedPairFindTheTruthEverywhere) {
  const LandscapeImages images = ShiftedPair();
  const Image gt(kWidth, kHeight, 1, static_cast<float>(kTrueDisparity));
  const DisparitySweep sweep = MakeSweep(0.0, 16.0, 0.25);
  // The border keeps the coarsest patch off the clamped right edge (see above).
  const std::vector<PixelSite> sites = DrawPixels(CandidatePixels(gt, 36, sweep), 60, 7);
  const std::vector<PixelRecord> records = AnalyseSites(images, gt, sites, sweep, NeighbourhoodOptions{});
  ASSERT_EQ(records.size(), 60u);
  int classes[3] = {0, 0, 0};
  for (const PixelRecord& r : records) ++classes[r.texture_class];
  for (int c = 0; c < 3; ++c) EXPECT_EQ(classes[c], 20);
  for (int l = 0; l < kNumLosses; ++l) {
    const ShapeSummary s = Summarise(records, l, [](const PixelRecord&) { return true; });
    EXPECT_EQ(s.pixels, 60);
    EXPECT_DOUBLE_EQ(s.argmin_within_1px, 1.0) << LossNames()[l];
    EXPECT_DOUBLE_EQ(s.argmin_within_2px, 1.0) << LossNames()[l];
    // GT sits exactly at a strict minimum, so it is always inside a basin.
    EXPECT_GT(s.basin_width_px, 0.0);
    EXPECT_GE(s.mean_local_minima, 1.0);
    for (const PixelRecord& r : records) EXPECT_GT(r.shape[l].basin_width, 0.0) << LossNames()[l];
  }
}

}  // namespace
}  // namespace zdepth
