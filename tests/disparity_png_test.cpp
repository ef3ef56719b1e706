// The 16-bit KITTI-convention disparity PNG: round trip within 1/256 px, invalid pixels,
// saturation, and the file format as any other tool writes it.

#include "src/io/disparity_png.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "src/io/stereo_pair.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

std::string TempFile(const std::string& name) {
  return (fs::temp_directory_path() / ("zdepth_png_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(DisparityPng, RoundTripsWithinAQuantisationStep) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(0.01f, 255.9f);
  Image disparity(37, 23, 1);
  for (float& v : disparity.data) v = d(rng);
  const std::string path = TempFile("round.png");
  WriteDisparityPng(path, disparity);
  const Image back = ReadDisparityPng(path);
  fs::remove(path);
  ASSERT_EQ(back.width, 37);
  ASSERT_EQ(back.height, 23);
  double worst = 0.0;
  for (std::size_t i = 0; i < back.data.size(); ++i) worst = std::max(worst, std::abs(double(back.data[i]) - disparity.data[i]));
  // Rounding to the nearest 1/256 px: at most half a step (plus float noise).
  EXPECT_LE(worst, 0.5 / 256 + 1e-5);
  EXPECT_LT(worst, 1.0 / 256);
}

TEST(DisparityPng, InvalidTinyAndHugeValues) {
  Image disparity(6, 1, 1);
  const float inf = std::numeric_limits<float>::infinity();
  const float values[6] = {0.0f, -3.0f, std::numeric_limits<float>::quiet_NaN(), inf, 0.001f, 300.0f};
  for (int x = 0; x < 6; ++x) disparity.at(0, 0, x) = values[x];
  const std::string path = TempFile("edge.png");
  WriteDisparityPng(path, disparity);
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  const Image back = ReadDisparityPng(path);
  fs::remove(path);
  ASSERT_EQ(raw.type(), CV_16UC1);
  // 0, negative, NaN, inf: no value (0). 0.001 px still has a value: the smallest, 1.
  // 300 px saturates at 65535.
  const uint16_t stored[6] = {0, 0, 0, 0, 1, 65535};
  for (int x = 0; x < 6; ++x) EXPECT_EQ(raw.at<uint16_t>(0, x), stored[x]) << x;
  EXPECT_FLOAT_EQ(back.at(0, 0, 4), 1.0f / 256);
  EXPECT_FLOAT_EQ(back.at(0, 0, 5), 65535.0f / 256);
  EXPECT_EQ(back.at(0, 0, 0), 0.0f);
}

TEST(DisparityPng, ReadsAFileWrittenByAnotherTool) {
  cv::Mat raw(2, 3, CV_16UC1, cv::Scalar(0));
  raw.at<uint16_t>(1, 2) = 256 * 12 + 128;  // 12.5 px in KITTI's encoding
  raw.at<uint16_t>(0, 1) = 64;              // 0.25 px
  const std::string path = TempFile("kitti.png");
  ASSERT_TRUE(cv::imwrite(path, raw));
  const Image d = ReadDisparityPng(path);
  fs::remove(path);
  EXPECT_FLOAT_EQ(d.at(0, 1, 2), 12.5f);
  EXPECT_FLOAT_EQ(d.at(0, 0, 1), 0.25f);
  EXPECT_EQ(d.at(0, 0, 0), 0.0f);
}

TEST(DisparityPng, BadFilesAreNamed) {
  const std::string path = TempFile("eight_bit.png");
  ASSERT_TRUE(cv::imwrite(path, cv::Mat(4, 4, CV_8UC1, cv::Scalar(7))));
  try {
    ReadDisparityPng(path);
    ADD_FAILURE() << "an 8-bit PNG was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "disparity PNG '" + path + "': not a single-channel 16-bit image");
  }
  fs::remove(path);
  EXPECT_THROW(ReadDisparityPng("/nonexistent/d.png"), InputError);
  EXPECT_THROW(WriteDisparityPng("/nonexistent/dir/d.png", Image(2, 2, 1, 1.0f)), std::runtime_error);
}

}  // namespace
}  // namespace zdepth
