// The evaluator's figures on a hand-made 4x4 example; every expected value below is
// derived by hand in the comments, from the definitions in src/eval/disparity_metrics.h.

#include "src/eval/disparity_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace zdepth {
namespace {

Image FromRows(const float (&rows)[4][4]) {
  Image image(4, 4, 1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) image.at(0, y, x) = rows[y][x];
  return image;
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// GT (0 = unknown). Landing positions x - d in the right view:
//   row 0:  -   0   1   2    all known pixels visible
//   row 1: -1   0  -1   0    x=0 out of view; x=1 hidden (x=2 lands at -1 < 0); x=2 out
//   row 2: -2  -1   0   1    x=0, x=1 out of view
//   row 3: -1   -   1   2    x=0 out of view
// Visible: (1,0) (2,0) (3,0) (3,1) (2,2) (3,2) (2,3) (3,3): 8 of the 14 known pixels.
const float kGt[4][4] = {{0, 1, 1, 1}, {1, 1, 3, 3}, {2, 2, 2, 2}, {1, 0, 1, 1}};
const float kVisible[4][4] = {{0, 1, 1, 1}, {0, 0, 0, 1}, {0, 0, 1, 1}, {0, 0, 1, 1}};

// Estimate; |d - gt| per known pixel ('-' = no value: 0, NaN or negative):
//   row 0:  (gt unknown)  0.5   0     -
//   row 1:  0             1.5   0     3
//   row 2:  0             -     2.5   0
//   row 3:  1             (gt unknown) 0.25  -
const float kEstimate[4][4] = {{5, 1.5f, 1, 0}, {1, 2.5f, 3, 6}, {2, kNaN, 4.5f, 2}, {2, 7, 1.25f, -1}};

TEST(DisparityMetrics, NonOccludedMaskFollowsTheOrderingRule) {
  const Image mask = NonOccludedMask(FromRows(kGt));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(mask.at(0, y, x), kVisible[y][x]) << x << "," << y;
}

TEST(DisparityMetrics, AllKnownPixelsOfTheHandExample) {
  // 14 known pixels, 11 with a value. Errors: 0.5 0 0 1.5 0 3 0 2.5 0 1 0.25.
  //   bad0.5: > 0.5 px: 1.5, 3, 2.5, 1 (0.5 is not > 0.5) + 3 without value = 7 / 14
  //   bad1: > 1 px: 1.5, 3, 2.5 (1 is not > 1) + 3 without value = 6 / 14
  //   bad2: 3, 2.5 + 3 = 5 / 14;  bad4: 0 + 3 = 3 / 14
  //   avgerr = 8.75 / 11;  rms = sqrt(18.8125 / 11)
  //   a90: ceil(0.9 * 11) = 10th smallest of 0 0 0 0 0 .25 .5 1 1.5 2.5 3 = 2.5
  const DisparityMetrics m = EvaluateDisparity(FromRows(kEstimate), FromRows(kGt));
  EXPECT_EQ(m.evaluated, 14u);
  EXPECT_EQ(m.with_value, 11u);
  EXPECT_NEAR(m.bad05, 100.0 * 7 / 14, 1e-9);
  EXPECT_NEAR(m.bad1, 100.0 * 6 / 14, 1e-9);
  EXPECT_NEAR(m.bad2, 100.0 * 5 / 14, 1e-9);
  EXPECT_NEAR(m.bad4, 100.0 * 3 / 14, 1e-9);
  EXPECT_NEAR(m.avgerr, 8.75 / 11, 1e-9);
  EXPECT_NEAR(m.rms, std::sqrt(18.8125 / 11), 1e-9);
  EXPECT_DOUBLE_EQ(m.a90, 2.5);
  EXPECT_NEAR(m.density, 11.0 / 14, 1e-12);
}

TEST(DisparityMetrics, NonOccludedPixelsOfTheHandExample) {
  // The 8 visible pixels: errors 0.5 0 - 3 2.5 0 0.25 -: 6 with a value.
  //   bad0.5 = bad1 = bad2: 3, 2.5 + 2 without value = 4 / 8;  bad4: 2 / 8
  //   avgerr = 6.25 / 6;  rms = sqrt(15.5625 / 6);  a90: ceil(5.4) = 6th smallest = 3
  const DisparityEvaluation e = EvaluateAgainstGt(FromRows(kEstimate), FromRows(kGt));
  const DisparityMetrics& m = e.nonocc;
  EXPECT_EQ(m.evaluated, 8u);
  EXPECT_EQ(m.with_value, 6u);
  EXPECT_NEAR(m.bad05, 50.0, 1e-9);
  EXPECT_NEAR(m.bad1, 50.0, 1e-9);
  EXPECT_NEAR(m.bad2, 50.0, 1e-9);
  EXPECT_NEAR(m.bad4, 25.0, 1e-9);
  EXPECT_NEAR(m.avgerr, 6.25 / 6, 1e-9);
  EXPECT_NEAR(m.rms, std::sqrt(15.5625 / 6), 1e-9);
  EXPECT_DOUBLE_EQ(m.a90, 3.0);
  EXPECT_NEAR(m.density, 0.75, 1e-12);
  EXPECT_EQ(e.all.evaluated, 14u);
}

TEST(DisparityMetrics, PerfectEstimateHasNoError) {
  const DisparityMetrics m = EvaluateDisparity(FromRows(kGt), FromRows(kGt));
  EXPECT_EQ(m.bad1, 0.0);
  EXPECT_EQ(m.avgerr, 0.0);
  EXPECT_EQ(m.a90, 0.0);
  EXPECT_EQ(m.density, 1.0);
}

TEST(DisparityMetrics, NoValueAnywhereGivesNaNErrorsAndFullBadRates) {
  const DisparityMetrics m = EvaluateDisparity(Image(4, 4, 1, 0.0f), FromRows(kGt));
  EXPECT_EQ(m.bad1, 100.0);
  EXPECT_EQ(m.bad4, 100.0);
  EXPECT_EQ(m.density, 0.0);
  EXPECT_TRUE(std::isnan(m.avgerr));
}

TEST(DisparityMetrics, RejectsSizeMismatchAndEmptyEvaluation) {
  EXPECT_THROW(EvaluateDisparity(Image(3, 4, 1), FromRows(kGt)), std::invalid_argument);
  EXPECT_THROW(EvaluateDisparity(Image(4, 4, 1), Image(4, 4, 1, 0.0f)), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
