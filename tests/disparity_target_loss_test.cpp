// The target pull of issue 25's capacity control (src/losses/disparity_target_loss.h),
// worked by hand.

#include "src/losses/disparity_target_loss.h"

#include <gtest/gtest.h>

#include <vector>

namespace zdepth {
namespace {

// d = 0.10 0.20 0.30 0.40 against t = 0.15 (unknown) 0.10 0.40: |V| = 3, the mean of
// 0.05, 0.20, 0.00 is 0.25 / 3; the derivative is w sign(d - t) / 3 on V: -1/3, 0 (unknown),
// +1/3, 0 (d = t), times the weight 2 and the scale 0.5, added to what grad holds.
TEST(DisparityTargetL1, ValueAndDerivativeByHand) {
  const std::vector<float> d = {0.10f, 0.20f, 0.30f, 0.40f}, t = {0.15f, 0.0f, 0.10f, 0.40f};
  std::vector<float> grad = {1.0f, 1.0f, 1.0f, 1.0f};
  const double value = DisparityTargetL1(d.data(), t.data(), d.size(), 2.0, grad.data(), 0.5);
  EXPECT_NEAR(value, 2.0 * 0.25 / 3.0, 1e-7);
  EXPECT_FLOAT_EQ(grad[0], 1.0f - 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(grad[1], 1.0f);
  EXPECT_FLOAT_EQ(grad[2], 1.0f + 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(grad[3], 1.0f);
  EXPECT_NEAR(DisparityTargetL1(d.data(), t.data(), d.size(), 2.0, nullptr, 0.5), value, 0.0);
}

TEST(DisparityTargetL1, NoKnownTargetIsNoTerm) {
  const std::vector<float> d = {0.1f, 0.2f}, t = {0.0f, -1.0f};
  std::vector<float> grad = {0.0f, 0.0f};
  EXPECT_EQ(DisparityTargetL1(d.data(), t.data(), d.size(), 1.0, grad.data(), 1.0), 0.0);
  EXPECT_EQ(grad, (std::vector<float>{0.0f, 0.0f}));
}

}  // namespace
}  // namespace zdepth
