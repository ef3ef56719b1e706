// The loss of whole disparity fields (src/landscape/uniform_disparity_profile.h), on pairs
// rendered from a known scene (tests/synthetic_stereo_scene.h), so that the right view's
// disparity and the minimum of every loss follow from the construction.

#include "src/landscape/uniform_disparity_profile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/synthetic_stereo_scene.h"

namespace zdepth {
namespace {

constexpr int kWidth = 256, kHeight = 128;

TEST(RightViewDisparity, MatchesTheSceneConstructionBesideAnOccluder) {
  const testing::SceneLayout layout;  // slanted plane and a box in front of it
  const testing::StereoScene scene = testing::SlantedPlaneWithBox(kWidth, kHeight, 3, layout);
  const std::vector<float> left(scene.disparity.begin(), scene.disparity.end());
  const std::vector<float> right = RightViewDisparity(left, kWidth, kHeight, 1.0);  // pixels
  // From the construction: right pixel x_r sees the box iff x_r + d_box lies in the box's
  // left-view rectangle, otherwise the plane at its row's disparity.
  const double d_box = layout.box * kWidth, bx0 = layout.x0 * kWidth, bx1 = layout.x1 * kWidth;
  const int by0 = static_cast<int>(layout.y0 * kHeight), by1 = static_cast<int>(layout.y1 * kHeight);
  int agree = 0, box_pixels = 0;
  for (int y = 0; y < kHeight; ++y) {
    const double d_bg = layout.near * kWidth + (layout.far - layout.near) * kWidth * (1.0 - double(y) / kHeight);
    for (int x = 0; x < kWidth; ++x) {
      const bool box = y >= by0 && y < by1 && x + d_box >= bx0 && x + d_box < bx1;
      box_pixels += box;
      agree += std::abs(right[y * kWidth + x] - (box ? d_box : d_bg)) < 1e-4;
    }
  }
  ASSERT_GT(box_pixels, 1000);
  // Rounding x - d to the nearest pixel can move the box's two edges by one column per row.
  EXPECT_GE(agree, kWidth * kHeight - 2 * (by1 - by0)) << "of " << kWidth * kHeight;
}

TEST(RightViewDisparity, AUniformFieldStaysUniformUpToTheBorder) {
  const std::vector<float> left(kWidth * kHeight, 0.1f);  // width fractions: 25.6 px
  const std::vector<float> right = RightViewDisparity(left, kWidth, kHeight, kWidth);
  for (float d : right) ASSERT_FLOAT_EQ(d, 0.1f);
}

TEST(UniformDisparityProfile, EveryLossIsLowestAtTheScenesUniformDisparity) {
  testing::SceneLayout layout;
  layout.far = layout.near = 0.05;           // a fronto-parallel plane at 0.05 of the width
  layout.x0 = layout.x1 = 0.0;               // and no box
  const testing::StereoScene scene = testing::SlantedPlaneWithBox(kWidth, kHeight, 11, layout);
  const std::vector<float> gt(kWidth * kHeight, 0.05f);
  const std::vector<double> c = UniformSweep(0.3, 0.01);
  ASSERT_EQ(c.size(), 31u);
  ASSERT_NEAR(c[5], 0.05, 1e-12);
  const std::vector<NamedLoss> losses = StudyLosses();
  ASSERT_EQ(losses.size(), 3u);
  const std::vector<UniformDisparityProfile> profiles = ProfilePair(scene.left, scene.right, gt, c, losses);
  for (std::size_t k = 0; k < losses.size(); ++k) {
    const auto& u = profiles[k].uniform;
    const auto best = std::min_element(u.begin(), u.end(), [](auto& a, auto& b) { return a.total < b.total; });
    EXPECT_EQ(best - u.begin(), 5) << losses[k].name;
    // The GT field here is the uniform field 0.05: the same fields, the same loss.
    EXPECT_NEAR(profiles[k].gt.total, u[5].total, 1e-9 * u[5].total) << losses[k].name;
    // Far from the truth the appearance terms grow: the sweep is not flat.
    EXPECT_GT(u[20].total, 2.0 * u[5].total) << losses[k].name;
  }
  // The losses differ where they should: L_PM is weighted only in zncc, L_SSIM only in ssim_l1.
  EXPECT_GT(profiles[0].uniform[20].pm, 0.0);
  EXPECT_EQ(profiles[0].uniform[20].ssim, 0.0);
  EXPECT_GT(profiles[2].uniform[20].ssim, 0.0);
  EXPECT_LT(profiles[1].uniform[20].total, profiles[0].uniform[20].total);  // w_p = 0
}

TEST(UniformDisparityProfile, MismatchedInputsAreRejected) {
  const Image a(32, 16, 3), b(32, 8, 3);
  EXPECT_THROW(ProfilePair(a, b, std::vector<float>(32 * 16), {0.0}, StudyLosses()), std::invalid_argument);
  EXPECT_THROW(ProfilePair(a, a, std::vector<float>(10), {0.0}, StudyLosses()), std::invalid_argument);
  EXPECT_THROW(ProfilePair(a, a, std::vector<float>(32 * 16), {}, StudyLosses()), std::invalid_argument);
}

TEST(DescendFrom, StopsAtTheFirstLocalMinimumDownhill) {
  const std::vector<double> curve = {5, 4, 3, 4, 2, 1, 1.5};
  EXPECT_EQ(DescendFrom(curve, 0), 2);  // 5 -> 4 -> 3, then both neighbours are higher
  EXPECT_EQ(DescendFrom(curve, 3), 5);  // 4: the lower neighbour is 2 (right), then 1
  EXPECT_EQ(DescendFrom(curve, 6), 5);
  EXPECT_EQ(DescendFrom(curve, 2), 2);
  EXPECT_EQ(DescendFrom(curve, 99), 5);  // clamped to the last sample
}

}  // namespace
}  // namespace zdepth
