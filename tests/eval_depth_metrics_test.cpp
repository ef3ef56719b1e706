// The KITTI depth measures, the evaluation mask and crops and the D1 rules on tiny inputs;
// every expected value is derived by hand in the comments from the definitions in
// src/eval/depth_metrics.h, eval_mask.h and d1_error.h (monodepth's evaluation script).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "src/eval/d1_error.h"
#include "src/eval/depth_metrics.h"
#include "src/eval/eval_mask.h"

namespace zdepth {
namespace {

TEST(EvalDepthMetrics, FourPixelsByHand) {
  // g:      2    4    10   4
  // p:      1    6    10   5
  // |g-p|:  1    2    0    1        |g-p|/g: 1/2  1/2  0  1/4      (g-p)^2/g: 1/2  1  0  1/4
  // ratio max(g/p, p/g): 2  1.5  1  1.25
  const DepthErrors e = ComputeDepthErrors({2, 4, 10, 4}, {1, 6, 10, 5});
  EXPECT_DOUBLE_EQ(e.abs_rel, 1.25 / 4);
  EXPECT_DOUBLE_EQ(e.sq_rel, 1.75 / 4);
  EXPECT_DOUBLE_EQ(e.rms, std::sqrt(6.0 / 4));
  const double l0 = std::log(2.0), l1 = std::log(4.0 / 6.0), l3 = std::log(4.0 / 5.0);
  EXPECT_NEAR(e.log_rms, std::sqrt((l0 * l0 + l1 * l1 + l3 * l3) / 4), 1e-15);
  // a1: ratio < 1.25 strictly: only the exact pixel (1.25 itself is not < 1.25).
  EXPECT_DOUBLE_EQ(e.a1, 0.25);
  // a2: < 1.5625: 1.5, 1, 1.25.  a3: < 1.953125: the same three (2 is not).
  EXPECT_DOUBLE_EQ(e.a2, 0.75);
  EXPECT_DOUBLE_EQ(e.a3, 0.75);
}

TEST(EvalDepthMetrics, ImagesWeighEquallyInTheMean) {
  // Image A (1 pixel): abs_rel 0.5; image B (3 exact pixels): 0. Mean over images 0.25,
  // not the pixel mean 0.125.
  const DepthErrors a = ComputeDepthErrors({2}, {1});
  const DepthErrors b = ComputeDepthErrors({1, 2, 3}, {1, 2, 3});
  const DepthErrors mean = MeanDepthErrors({a, b});
  EXPECT_DOUBLE_EQ(mean.abs_rel, 0.25);
  EXPECT_DOUBLE_EQ(mean.a1, 0.5);  // (0 + 1) / 2
  EXPECT_THROW(MeanDepthErrors({}), std::invalid_argument);
}

TEST(EvalDepthMetrics, RejectsEmptyMismatchedAndNonPositive) {
  EXPECT_THROW(ComputeDepthErrors({}, {}), std::invalid_argument);
  EXPECT_THROW(ComputeDepthErrors({1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(ComputeDepthErrors({1}, {0}), std::invalid_argument);
  EXPECT_THROW(ComputeDepthErrors({1}, {std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
}

TEST(EvalDepthMetrics, ClippingToTheDepthRange) {
  EXPECT_DOUBLE_EQ(ClipDepth(5e-4, 1e-3, 80), 1e-3);
  EXPECT_DOUBLE_EQ(ClipDepth(-3, 1e-3, 80), 1e-3);
  EXPECT_DOUBLE_EQ(ClipDepth(80, 1e-3, 80), 80);
  EXPECT_DOUBLE_EQ(ClipDepth(80.5, 1e-3, 80), 80);
  EXPECT_DOUBLE_EQ(ClipDepth(std::numeric_limits<double>::infinity(), 1e-3, 80), 80);
  EXPECT_DOUBLE_EQ(ClipDepth(42, 1e-3, 80), 42);
  // Clipping changes the figures: g = 100 (kept by the kitti split's mask), p = 200 -> 80:
  // abs_rel |100 - 80| / 100 = 0.2, where the unclipped prediction would give 1.
  EXPECT_DOUBLE_EQ(ComputeDepthErrors({100}, {ClipDepth(200, 1e-3, 80)}).abs_rel, 0.2);
}

// Products computed exactly in decimal, then truncated (numpy's astype(np.int32)):
//   Garg 375 x 1242:  0.40810811*375 = 153.04054125   0.99189189*375 = 371.95945875
//                     0.03594771*1242 = 44.64705582   0.96405229*1242 = 1197.35294418
//   Eigen 375 x 1242: 0.3324324*375 = 124.66215       0.91351351*375 = 342.56756625
//                     0.0359477*1242 = 44.6470434     right as Garg: 1197
//   Garg 370 x 1224:  0.40810811*370 = 151.0000007    0.99189189*370 = 366.9999993
//                     0.03594771*1224 = 43.99999704   0.96405229*1224 = 1180.00000296
TEST(EvalMask, CropBoundsAreTheTruncatedFractions) {
  const CropBounds garg = ComputeCrop(EvalCrop::kGarg, 375, 1242);
  EXPECT_EQ(garg.top, 153);
  EXPECT_EQ(garg.bottom, 371);
  EXPECT_EQ(garg.left, 44);
  EXPECT_EQ(garg.right, 1197);
  const CropBounds eigen = ComputeCrop(EvalCrop::kEigen, 375, 1242);
  EXPECT_EQ(eigen.top, 124);
  EXPECT_EQ(eigen.bottom, 342);
  EXPECT_EQ(eigen.left, 44);
  EXPECT_EQ(eigen.right, 1197);
  const CropBounds garg370 = ComputeCrop(EvalCrop::kGarg, 370, 1224);
  EXPECT_EQ(garg370.top, 151);
  EXPECT_EQ(garg370.bottom, 366);  // 366.9999993 truncates down, not rounds up
  EXPECT_EQ(garg370.left, 43);     // 43.99999704 truncates down
  EXPECT_EQ(garg370.right, 1180);
  const CropBounds none = ComputeCrop(EvalCrop::kNone, 5, 7);
  EXPECT_EQ(none.top, 0);
  EXPECT_EQ(none.bottom, 5);
  EXPECT_EQ(none.left, 0);
  EXPECT_EQ(none.right, 7);
  EXPECT_THROW(ComputeCrop(EvalCrop::kGarg, 0, 10), std::invalid_argument);
}

TEST(EvalMask, OpenIntervalOfGtDepth) {
  // One row: 0 (no GT), exactly min, just above min, inside, just below max, exactly max,
  // above max, NaN. min = 1e-3 as float equals the GT float(1e-3): not strictly greater.
  Image gt(8, 1, 1);
  const float values[8] = {0.0f, 1e-3f, 1.1e-3f, 40.0f, 79.99f, 80.0f, 80.5f,
                           std::numeric_limits<float>::quiet_NaN()};
  for (int x = 0; x < 8; ++x) gt.at(0, 0, x) = values[x];
  const std::vector<std::uint8_t> mask = DepthEvalMask(gt, 1e-3, 80.0, EvalCrop::kNone);
  const std::vector<std::uint8_t> expected = {0, 0, 1, 1, 1, 0, 0, 0};
  EXPECT_EQ(mask, expected);
  EXPECT_THROW(DepthEvalMask(gt, 80, 80, EvalCrop::kNone), std::invalid_argument);
}

TEST(EvalMask, CropLimitsTheMaskToItsRowsAndColumns) {
  // 100 x 30 image, all GT 10 m. Garg: rows [floor(40.810811), floor(99.189189)) = [40, 99),
  // columns [floor(1.0784313), floor(28.9215687)) = [1, 28): 59 x 27 = 1593 pixels.
  Image gt(30, 100, 1, 10.0f);
  const std::vector<std::uint8_t> mask = DepthEvalMask(gt, 1e-3, 80, EvalCrop::kGarg);
  std::size_t count = 0;
  for (std::uint8_t m : mask) count += m;
  EXPECT_EQ(count, 59u * 27u);
  EXPECT_EQ(mask[39 * 30 + 5], 0);   // row 39 is above the crop
  EXPECT_EQ(mask[40 * 30 + 1], 1);   // first row, first column inside
  EXPECT_EQ(mask[98 * 30 + 27], 1);  // last row, last column inside
  EXPECT_EQ(mask[99 * 30 + 5], 0);   // row 99 is the excluded end
  EXPECT_EQ(mask[50 * 30 + 0], 0);   // column 0 is left of the crop
  EXPECT_EQ(mask[50 * 30 + 28], 0);  // column 28 is the excluded end
}

TEST(EvalD1, MonodepthCountsTheBoundaryDevkitDoesNot) {
  // gt 60, est 63: e = 3, e/g = 1/20 = 0.05: on both thresholds.
  EXPECT_TRUE(IsD1Outlier(63, 60, D1Rule::kMonodepth));
  EXPECT_FALSE(IsD1Outlier(63, 60, D1Rule::kDevkit));
  // gt 60, est 56.5: e = 3.5, e/g = 0.0583: beyond both, for both rules.
  EXPECT_TRUE(IsD1Outlier(56.5, 60, D1Rule::kMonodepth));
  EXPECT_TRUE(IsD1Outlier(56.5, 60, D1Rule::kDevkit));
  // gt 100, est 104: e = 4 >= 3 but e/g = 0.04 < 0.05: an inlier for both.
  EXPECT_FALSE(IsD1Outlier(104, 100, D1Rule::kMonodepth));
  EXPECT_FALSE(IsD1Outlier(104, 100, D1Rule::kDevkit));
  // gt 40, est 42: e/g = 0.05 but e = 2 < 3: an inlier for both.
  EXPECT_FALSE(IsD1Outlier(42, 40, D1Rule::kMonodepth));
  // The four together: monodepth 2 of 4 = 50 %, devkit 1 of 4 = 25 %.
  const std::vector<double> est = {63, 56.5, 104, 42}, gt = {60, 60, 100, 40};
  EXPECT_DOUBLE_EQ(D1All(est, gt, D1Rule::kMonodepth), 50.0);
  EXPECT_DOUBLE_EQ(D1All(est, gt, D1Rule::kDevkit), 25.0);
  EXPECT_THROW(D1All({}, {}, D1Rule::kDevkit), std::invalid_argument);
}

TEST(EvalD1, RuleNames) {
  EXPECT_EQ(ParseD1Rule("monodepth"), D1Rule::kMonodepth);
  EXPECT_EQ(ParseD1Rule("devkit"), D1Rule::kDevkit);
  EXPECT_THROW(ParseD1Rule("kitti"), std::invalid_argument);
  EXPECT_EQ(D1RuleName(D1Rule::kDevkit), "devkit");
}

}  // namespace
}  // namespace zdepth
