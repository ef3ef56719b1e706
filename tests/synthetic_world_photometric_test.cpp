// The synthetic world's camera model (src/world/photometric_camera.h): the right camera's
// gain / bias / gamma jitter is off at strength 0 and bounded by the documented ranges at
// strength 1; a noise-free, jitter-free image is the 1/2.2 gamma encoding of the exposed
// radiance, rounded to 8 bits.

#include "src/world/photometric_camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace zdepth::world {
namespace {

TEST(SyntheticWorldPhotometric, JitterStrengthZeroIsTheLeftCameraAndOneStaysInItsRanges) {
  bool any_differs = false;
  for (int drive = 0; drive < 20; ++drive) {
    const CameraResponse off = RightCameraResponse(7, drive, 0.0);
    EXPECT_EQ(off.gain, 1.0);
    EXPECT_EQ(off.bias, 0.0);
    EXPECT_EQ(off.gamma, 1.0);
    const CameraResponse mild = RightCameraResponse(7, drive, 1.0);
    EXPECT_LE(std::fabs(mild.gain - 1.0), 0.06);
    EXPECT_LE(std::fabs(mild.bias), 0.01);
    EXPECT_LE(std::fabs(mild.gamma - 1.0), 0.05);
    any_differs |= mild.gain != 1.0 && mild.bias != 0.0 && mild.gamma != 1.0;
    // The strength scales the deviation linearly.
    const CameraResponse strong = RightCameraResponse(7, drive, 2.0);
    EXPECT_NEAR(strong.gain - 1.0, 2.0 * (mild.gain - 1.0), 1e-12);
  }
  EXPECT_TRUE(any_differs);
}

TEST(SyntheticWorldPhotometric, NoiseFreeImageIsTheGammaEncodedExposure) {
  Image radiance(4, 1, 3);
  const float values[4] = {0.0f, 0.05f, 0.2f, 0.9f};
  for (int x = 0; x < 4; ++x)
    for (int c = 0; c < 3; ++c) radiance.at(c, 0, x) = values[x];
  SensorNoise none;
  none.shot = 0.0;
  none.read = 0.0;
  const double exposure = 1.1;
  const cv::Mat image = FormImage(radiance, exposure, CameraResponse{}, none, 1);
  for (int x = 0; x < 4; ++x) {
    const double expected = std::round(255.0 * std::pow(std::fmin(1.0, exposure * values[x]), 1.0 / 2.2));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(image.at<cv::Vec3b>(0, x)[c], expected) << x;
  }
  // Gain 1.5 and gamma 1.2 on the right camera: (1.5 v)^(1 / (2.2 * 1.2)).
  CameraResponse right;
  right.gain = 1.5;
  right.gamma = 1.2;
  const cv::Mat other = FormImage(radiance, 1.0, right, none, 1);
  EXPECT_EQ(other.at<cv::Vec3b>(0, 2)[0], std::round(255.0 * std::pow(1.5 * 0.2f, 1.0 / (2.2 * 1.2))));
}

}  // namespace
}  // namespace zdepth::world
