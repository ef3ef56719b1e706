#include "src/image/pyramid.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/test_images.h"

namespace zdepth {
namespace {

TEST(Pyramid, HalvesSizesWithFloor) {
  const auto pyr = BuildPyramid(testing::TexturedImage(641, 555, 3, 1));
  ASSERT_EQ(pyr.size(), 4u);
  const int widths[] = {641, 320, 160, 80}, heights[] = {555, 277, 138, 69};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(pyr[k].width, widths[k]);
    EXPECT_EQ(pyr[k].height, heights[k]);
    EXPECT_EQ(pyr[k].channels, 3);
  }
}

TEST(Pyramid, EvenSizesAverageTwoByTwoBlocks) {
  const Image image = testing::TexturedImage(64, 32, 1, 2);
  const auto pyr = BuildPyramid(image, 2);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) {
      const double block = (image.at(0, 2 * y, 2 * x) + image.at(0, 2 * y, 2 * x + 1) +
                            image.at(0, 2 * y + 1, 2 * x) + image.at(0, 2 * y + 1, 2 * x + 1)) / 4.0;
      EXPECT_NEAR(pyr[1].at(0, y, x), block, 1e-6);
    }
}

TEST(Pyramid, PreservesTheMean) {
  for (auto size : {std::pair{512, 256}, std::pair{641, 555}}) {
    const Image image = testing::TexturedImage(size.first, size.second, 3, 3);
    const double mean = MeanIntensity(image);
    for (const Image& level : BuildPyramid(image)) {
      EXPECT_NEAR(MeanIntensity(level), mean, 1e-5) << level.width << "x" << level.height;
    }
  }
}

TEST(Pyramid, DisparityScalesWithWidth) {
  EXPECT_DOUBLE_EQ(DisparityScale(641, 320), 320.0 / 641.0);
  EXPECT_DOUBLE_EQ(DisparityScale(512, 64), 0.125);
}

// Rebuilding into a pyramid that held a bigger image (reused storage) gives exactly the
// 2x2 block averages of the new image, and no trace of the old one.
TEST(Pyramid, RebuildInPlaceOverwritesAnOlderPyramid) {
  std::vector<Image> pyr;
  BuildPyramid(testing::TexturedImage(200, 120, 3, 5), 4, &pyr);
  const Image image = testing::TexturedImage(64, 32, 1, 2);
  BuildPyramid(image, 2, &pyr);
  ASSERT_EQ(pyr.size(), 2u);
  EXPECT_EQ(pyr[0].data, image.data);
  ASSERT_EQ(pyr[1].width, 32);
  ASSERT_EQ(pyr[1].height, 16);
  ASSERT_EQ(pyr[1].channels, 1);
  ASSERT_EQ(pyr[1].data.size(), 32u * 16u);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) {
      const double block = (image.at(0, 2 * y, 2 * x) + image.at(0, 2 * y, 2 * x + 1) +
                            image.at(0, 2 * y + 1, 2 * x) + image.at(0, 2 * y + 1, 2 * x + 1)) / 4.0;
      EXPECT_NEAR(pyr[1].at(0, y, x), block, 1e-6);
    }
  EXPECT_THROW(BuildPyramid(pyr[0], 2, &pyr), std::invalid_argument);  // aliasing
}

TEST(Pyramid, RejectsTooManyLevels) {
  EXPECT_THROW(BuildPyramid(Image(8, 8, 1), 4), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
