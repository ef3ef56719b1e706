// The left-right check and background fill on one hand-made row (expected values derived
// in the comments from the rule in src/optimize/occlusion_fill.h).

#include "src/optimize/occlusion_fill.h"

#include <gtest/gtest.h>

#include <vector>

namespace zdepth {
namespace {

// Width 12, one row.
//   d_l = 1 1 1 1 9 4 4 4 4 4 4 4,   d_r = 1 1 1 4 4 4 4 4 4 4 4 4
// Left check (u = x - d_l, needs u >= 0 and |d_l - d_r(u)| <= 1):
//   x=0: u=-1 out; x=1..3: d_r(0..2) = 1 ok; x=4: u=-5 out; x=5, 6: d_r(1), d_r(2) = 1 vs 4 bad;
//   x=7..11: d_r(3..7) = 4 ok.
// Fill: x=0 <- 1 (only a right neighbour); x=4, 5, 6 <- min(1 from x=3, 4 from x=7) = 1.
// Right check (u = x + d_r <= 11): x=0..2 -> d_l(1..3) = 1 ok; x=3..7 -> d_l(7..11) = 4 ok;
//   x=8..11: u >= 12 out, filled with 4 from x=7 (no consistent pixel to their right).
DisparityFields Row() {
  DisparityFields f(12, 1);
  f.left = {1, 1, 1, 1, 9, 4, 4, 4, 4, 4, 4, 4};
  f.right = {1, 1, 1, 4, 4, 4, 4, 4, 4, 4, 4, 4};
  return f;
}

TEST(OcclusionFill, ChecksBothViewsAndFillsWithTheBackground) {
  DisparityFields f = Row();
  const ConsistencyMasks masks = CheckConsistency(f, 1.0);
  const std::vector<bool> ok_left = {false, true, true, true, false, false, false, true, true, true, true, true};
  const std::vector<bool> ok_right = {true, true, true, true, true, true, true, true, false, false, false, false};
  EXPECT_EQ(masks.left, ok_left);
  EXPECT_EQ(masks.right, ok_right);
  const OcclusionFillReport report = FillInconsistentPixels(masks, &f);
  EXPECT_EQ(report.filled_left, 4u);
  EXPECT_EQ(report.filled_right, 4u);
  EXPECT_EQ(f.left, (std::vector<double>{1, 1, 1, 1, 1, 1, 1, 4, 4, 4, 4, 4}));
  EXPECT_EQ(f.right, Row().right);
}

TEST(OcclusionFill, APixelFlaggedByEitherCheckIsFilled) {
  DisparityFields f = Row();
  ConsistencyMasks first = CheckConsistency(f, 1.0);
  ConsistencyMasks second = first;
  second.left[2] = false;  // consistent in the first check only
  const OcclusionFillReport report = FillInconsistentPixels(Intersect(first, second), &f);
  EXPECT_EQ(report.filled_left, 5u);
  EXPECT_EQ(f.left[2], 1.0);  // min(1 from x=1, 1 from x=3)
}

TEST(OcclusionFill, ToleranceDecides) {
  // With tolerance 3 the pixels x=5, 6 (|4 - 1| = 3) pass.
  const ConsistencyMasks masks = CheckConsistency(Row(), 3.0);
  EXPECT_TRUE(masks.left[5]);
  EXPECT_TRUE(masks.left[6]);
  EXPECT_FALSE(masks.left[4]);  // out of view whatever the tolerance
}

}  // namespace
}  // namespace zdepth
