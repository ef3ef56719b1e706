#include "src/common/gradient_comparison.h"

#include <gtest/gtest.h>

#include <cmath>

namespace zdepth {
namespace {

TEST(GradientComparison, RelativeErrorUsesTheLargerMagnitudeOrTheFloor) {
  GradientCheckRow row{"x", 0, 0, 1e-3, 1e-10};
  const double a[] = {1.0, -2.0, 1e-14};
  const double b[] = {1.001, -2.0, 3e-14};
  CompareGradients(a, b, 3, &row);
  EXPECT_NEAR(row.max_abs_error, 1e-3, 1e-12);
  EXPECT_NEAR(row.max_rel_error, 1e-3 / 1.001, 1e-12);  // the 1e-14 pair is under the floor
  EXPECT_EQ(row.compared, 3u);
  EXPECT_TRUE(row.passed());
}

TEST(GradientComparison, NaNAndEmptyComparisonsFail) {
  GradientCheckRow empty{"none", 0, 0, 1.0, 0.0};
  EXPECT_FALSE(empty.passed());
  GradientCheckRow row{"nan", 0, 0, 1.0, 1e-12};
  const double a[] = {NAN}, b[] = {1.0};
  CompareGradients(a, b, 1, &row);
  EXPECT_FALSE(row.passed());
}

TEST(GradientComparison, AWrongSignIsARelativeErrorOfTwo) {
  GradientCheckRow row{"sign", 0, 0, 1e-8, 1e-12};
  const double a[] = {0.5}, b[] = {-0.5};
  CompareGradients(a, b, 1, &row);
  EXPECT_DOUBLE_EQ(row.max_rel_error, 2.0);
  EXPECT_FALSE(row.passed());
}

}  // namespace
}  // namespace zdepth
