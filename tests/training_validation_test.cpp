// The validation's depth figures (src/training/validation.h) on hand-made maps: GT depth
// 20 m with f B = 500 px m is a disparity of 25 px; on a 100-pixel-wide GT that is the width
// fraction 0.25. A prediction of 0.3 (30 px, 16.67 m) has abs_rel |16.67 - 20| / 20 = 1/6
// and is a D1 outlier (5 px >= 3 and >= 5 % of 25); 0.27 (27 px, 18.52 m) has abs_rel
// 0.0741 and is not (2 px < 3). GT pixels that are 0 or beyond 80 m are not evaluated.

#include "src/training/validation.h"

#include <gtest/gtest.h>

namespace zdepth {
namespace {

TEST(ValidationDepthFigures, MatchTheHandComputedValues) {
  Image gt(100, 2, 1, 20.0f);
  gt.at(0, 0, 7) = 0.0f;   // unknown
  gt.at(0, 1, 9) = 90.0f;  // beyond 80 m
  Image disparity(100, 2, 1);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 100; ++x) disparity.at(0, y, x) = x < 50 ? 0.3f : 0.27f;
  double abs_rel = 0, d1 = 0;
  ASSERT_TRUE(DepthFigures(disparity, gt, 500.0, &abs_rel, &d1));
  // 198 evaluated pixels (2 rows of 100, 2 skipped): 98 at 0.3 (x < 50), 100 at 0.27.
  const double rel_high = (20.0 - 500.0 / 30.0) / 20.0, rel_low = (20.0 - 500.0 / 27.0) / 20.0;
  EXPECT_NEAR(abs_rel, (98 * rel_high + 100 * rel_low) / 198, 1e-6);
  EXPECT_NEAR(d1, 100.0 * 98 / 198, 1e-9);
  // A prediction at another resolution is resized to the GT's: constant maps stay constant.
  Image small(50, 1, 1, 0.25f);
  ASSERT_TRUE(DepthFigures(small, gt, 500.0, &abs_rel, &d1));
  EXPECT_NEAR(abs_rel, 0.0, 1e-6);
  EXPECT_EQ(d1, 0.0);
  Image empty_gt(100, 2, 1, 0.0f);
  EXPECT_FALSE(DepthFigures(disparity, empty_gt, 500.0, &abs_rel, &d1));
}

}  // namespace
}  // namespace zdepth
