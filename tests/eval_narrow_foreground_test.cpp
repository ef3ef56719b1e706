// The narrow-foreground mask and its scores (src/eval/narrow_foreground.h) on a drawn GT:
// which pixels the definition takes follows by hand from its inequalities.

#include <gtest/gtest.h>

#include <stdexcept>

#include "src/eval/narrow_foreground.h"

namespace zdepth {
namespace {

constexpr int kWidth = 200, kHeight = 4;
constexpr NarrowForegroundOptions kOptions{/*offset=*/10, /*ratio=*/1.5};

// Background 10 px. A pole of 4 px at 30 px (columns 40-43); a wall of 40 px at 30 px
// (columns 80-119), wider than 2 o = 20; a bar of 4 px at 14 px (columns 150-153), only
// 1.4 x the background; a pole of 4 px at 30 px beside a hole of unknown GT (columns 180-183,
// unknown at 190-199).
Image DrawnGt() {
  Image g(kWidth, kHeight, 1, 10.0f);
  for (int y = 0; y < kHeight; ++y) {
    float* r = g.row(0, y);
    for (int x = 40; x < 44; ++x) r[x] = 30.0f;
    for (int x = 80; x < 120; ++x) r[x] = 30.0f;
    for (int x = 150; x < 154; ++x) r[x] = 14.0f;
    for (int x = 180; x < 184; ++x) r[x] = 30.0f;
    for (int x = 190; x < 200; ++x) r[x] = 0.0f;
  }
  return g;
}

TEST(EvalNarrowForeground, TakesThePoleOnly) {
  const Image g = DrawnGt();
  const NarrowForeground n = FindNarrowForeground(g, kOptions);
  // Pole columns 40-43: x - 10 and x + 10 (30-33, 50-53) are background, 30 > 1.5 x 10.
  // Wall: for x in 80-119 one of x -/+ 10 lies in the wall (wall width 40 > 20), so b = 30.
  // Bar: 14 < 1.5 x 10. Pole at 180-183: x + 10 = 190-193 is unknown.
  EXPECT_EQ(n.pixels, 4u * kHeight);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * kWidth + x;
      EXPECT_EQ(n.mask[i], x >= 40 && x < 44 ? 1 : 0) << "x " << x << " y " << y;
      if (n.mask[i]) {
        EXPECT_EQ(n.background[i], 10.0f);
      }
    }
  }
}

TEST(EvalNarrowForeground, ANarrowWallIsTaken) {
  // The wall's negative control: at 16 px wide (< 2 o) its middle columns see background on
  // both sides: x - 10 < 80 and x + 10 > 95, so x = 86..89.
  Image g(kWidth, 1, 1, 10.0f);
  for (int x = 80; x < 96; ++x) g.row(0, 0)[x] = 30.0f;
  const NarrowForeground n = FindNarrowForeground(g, kOptions);
  EXPECT_EQ(n.pixels, 4u);
  for (int x = 86; x < 90; ++x) EXPECT_EQ(n.mask[x], 1) << x;
}

TEST(EvalNarrowForeground, ScoresResolvedAndD1) {
  const Image g = DrawnGt();
  const NarrowForeground n = FindNarrowForeground(g, kOptions);
  // The GT itself: every pole pixel resolved and a D1 inlier.
  NarrowForegroundScore exact = ScoreNarrowForeground(n, g, g);
  EXPECT_EQ(exact.pixels, 16u);
  EXPECT_DOUBLE_EQ(exact.resolved_share(), 1.0);
  EXPECT_DOUBLE_EQ(exact.d1_inlier_share(), 1.0);
  // The background painted over the pole (what a net that misses it predicts): no step, none resolved,
  // all D1 outliers (|10 - 30| = 20 >= 3 and 20 / 30 >= 0.05).
  Image missed(kWidth, kHeight, 1, 10.0f);
  const NarrowForegroundScore miss = ScoreNarrowForeground(n, g, missed);
  EXPECT_EQ(miss.resolved, 0u);
  EXPECT_EQ(miss.d1_inliers, 0u);
  // A flat prediction far above the pole (an untrained net's ~186 px): no step, none resolved.
  const NarrowForegroundScore flat = ScoreNarrowForeground(n, g, Image(kWidth, kHeight, 1, 186.0f));
  EXPECT_EQ(flat.resolved, 0u);
  // The GT plus 50 px everywhere: every step kept, so all resolved, but all D1 outliers.
  Image biased = g;
  for (float& v : biased.data) v += 50.0f;
  const NarrowForegroundScore bias = ScoreNarrowForeground(n, g, biased);
  EXPECT_EQ(bias.resolved, 16u);
  EXPECT_EQ(bias.d1_inliers, 0u);
  // Over a background predicted at 10 (columns 30-33 and 50-53), half the GT's step 30 - 10 is
  // 10: 20.5 is resolved (step 10.5) but a D1 outlier (9.5 px, 32 %); 19.5 is neither; 28 is
  // both (step 18; 2 px < 3).
  Image partial(kWidth, kHeight, 1, 10.0f);
  for (int y = 0; y < kHeight; ++y) {
    partial.row(0, y)[40] = 20.5f;
    partial.row(0, y)[41] = 19.5f;
    partial.row(0, y)[42] = 28.0f;
    partial.row(0, y)[43] = 28.0f;
  }
  const NarrowForegroundScore part = ScoreNarrowForeground(n, g, partial);
  EXPECT_EQ(part.resolved, 3u * kHeight);
  EXPECT_EQ(part.d1_inliers, 2u * kHeight);
  exact += part;
  EXPECT_EQ(exact.pixels, 32u);
  EXPECT_EQ(exact.resolved, 16u + 12u);
  EXPECT_EQ(exact.d1_inliers, 16u + 8u);
}

TEST(EvalNarrowForeground, RejectsBadInput) {
  const Image g = DrawnGt();
  EXPECT_THROW(FindNarrowForeground(g, {0, 1.5}), std::invalid_argument);
  EXPECT_THROW(FindNarrowForeground(g, {10, 1.0}), std::invalid_argument);
  EXPECT_THROW(FindNarrowForeground(Image(4, 4, 3), kOptions), std::invalid_argument);
  const NarrowForeground n = FindNarrowForeground(g, kOptions);
  EXPECT_THROW(ScoreNarrowForeground(n, g, Image(kWidth / 2, kHeight, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
