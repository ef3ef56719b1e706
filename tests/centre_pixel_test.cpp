// CentrePixel (src/image/centre_pixel.h), worked by hand: the world's 1242 px read at 256 px.

#include "src/image/centre_pixel.h"

#include <gtest/gtest.h>

namespace zdepth {
namespace {

TEST(CentrePixel, ReadsTheFullPixelAtEachGridPixelsCentre) {
  EXPECT_EQ(CentrePixel(0, 256, 1242), 2);       // 0.5 x 1242 / 256 = 2.43
  EXPECT_EQ(CentrePixel(100, 256, 1242), 487);   // 100.5 x 4.852 = 487.6
  EXPECT_EQ(CentrePixel(255, 256, 1242), 1239);  // 255.5 x 4.852 = 1239.6
  EXPECT_EQ(CentrePixel(3, 4, 4), 3);            // the same size: the identity
  EXPECT_EQ(CentrePixel(1, 2, 1), 0);            // a finer grid is clamped to the last pixel
}

}  // namespace
}  // namespace zdepth
