// KITTI uint16 PNG depth (metres x 256) and disparity (px x 256): stored values worked out
// by hand, round trip, and rejection (naming the file) of 8-bit, colour and broken files.

#include "src/kitti/kitti_png.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "src/io/stereo_pair.h"
#include "tests/kitti_test_files.h"

namespace zdepth::kitti {
namespace {

using testing::ErrorOf;
using testing::KittiTempDir;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(KittiPng, DepthIsStoredAsMetresTimes256) {
  KittiTempDir dir;
  const float values[8] = {1.0f, 80.0f, 1.0f / 256, 0.0f, -2.0f, std::numeric_limits<float>::quiet_NaN(), 300.0f, 12.3456f};
  // round(256 v): 256, 20480, 1, none, none, none, saturated, round(3160.47) = 3160.
  const std::uint16_t stored[8] = {256, 20480, 1, 0, 0, 0, 65535, 3160};
  Image depth(4, 2, 1);
  for (int i = 0; i < 8; ++i) depth.data[i] = values[i];
  const std::string path = dir.File("depth.png");
  WriteKittiDepthPng(path, depth);
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(raw.at<std::uint16_t>(i / 4, i % 4), stored[i]) << i;
  const Image back = ReadKittiDepthPng(path);
  ASSERT_EQ(back.width, 4);
  ASSERT_EQ(back.height, 2);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(back.data[i], stored[i] / 256.0f) << i;
}

TEST(KittiPng, ReadsPngsWrittenByOtherTools) {
  KittiTempDir dir;
  cv::Mat raw(1, 3, CV_16UC1);
  raw.at<std::uint16_t>(0, 0) = 0;
  raw.at<std::uint16_t>(0, 1) = 512;    // 2 px / 2 m
  raw.at<std::uint16_t>(0, 2) = 65535;  // 255.99609375
  const std::string path = dir.File("kitti.png");
  ASSERT_TRUE(cv::imwrite(path, raw));
  for (const Image& map : {ReadKittiDepthPng(path), ReadDisparityPng(path)}) {
    EXPECT_EQ(map.data[0], 0.0f);
    EXPECT_EQ(map.data[1], 2.0f);
    EXPECT_EQ(map.data[2], 255.99609375f);
  }
}

TEST(KittiPng, RejectsEightBitColourAndBrokenFilesNamingThem) {
  KittiTempDir dir;
  const std::pair<std::string, cv::Mat> wrong[] = {
      {"grey8.png", cv::Mat(3, 4, CV_8UC1, cv::Scalar(9))},
      {"colour8.png", cv::Mat(3, 4, CV_8UC3, cv::Scalar(1, 2, 3))},
      {"colour16.png", cv::Mat(3, 4, CV_16UC3, cv::Scalar(256, 512, 768))},
      {"grey_alpha16.png", cv::Mat(3, 4, CV_16UC4, cv::Scalar(256, 256, 256, 65535))},
  };
  for (const auto& [name, mat] : wrong) {
    const std::string path = dir.File(name);
    ASSERT_TRUE(cv::imwrite(path, mat));
    for (int kind = 0; kind < 2; ++kind) {
      const std::string e = ErrorOf([&] { kind == 0 ? ReadKittiDepthPng(path) : ReadDisparityPng(path); });
      EXPECT_TRUE(Contains(e, "'" + path + "'") && Contains(e, "not a single-channel 16-bit image")) << e;
      EXPECT_TRUE(Contains(e, kind == 0 ? "depth PNG" : "disparity PNG")) << e;
    }
    EXPECT_THROW(ReadKittiDepthPng(path), InputError);
  }
  const std::string text = dir.Write("text.png", "not a png at all");
  std::string e = ErrorOf([&] { ReadKittiDepthPng(text); });
  EXPECT_TRUE(Contains(e, text) && Contains(e, "corrupt")) << e;
  const std::string missing = dir.File("missing.png");
  e = ErrorOf([&] { ReadKittiDepthPng(missing); });
  EXPECT_TRUE(Contains(e, missing) && Contains(e, "no such file")) << e;
  e = ErrorOf([&] { WriteKittiDepthPng("/nonexistent/dir/d.png", Image(2, 2, 1, 1.0f)); });
  EXPECT_TRUE(Contains(e, "/nonexistent/dir/d.png")) << e;
  EXPECT_THROW(WriteKittiDepthPng(dir.File("rgb.png"), Image(2, 2, 3, 1.0f)), std::runtime_error);
}

}  // namespace
}  // namespace zdepth::kitti
