#include "src/io/stereo_pair.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "tests/test_images.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

const std::string kAloe = "data/middlebury/aloe/";

StereoPairOptions Aloe(double scale) {
  StereoPairOptions o;
  o.left_path = testing::SourcePath(kAloe + "aloeL.jpg");
  o.right_path = testing::SourcePath(kAloe + "aloeR.jpg");
  o.gt_path = testing::SourcePath(kAloe + "aloeGT.png");
  o.scale = scale;
  return o;
}

// The message of the InputError that loading throws, or "" if none.
std::string LoadError(const StereoPairOptions& o) {
  try {
    LoadStereoPair(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("zdepth_test_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

TEST(StereoPair, LoadsTheShippedAloePairAtFullSize) {
  const StereoPair pair = LoadStereoPair(Aloe(1.0));
  EXPECT_EQ(pair.left.width, 1282);
  EXPECT_EQ(pair.left.height, 1110);
  EXPECT_EQ(pair.left.channels, 3);
  EXPECT_EQ(pair.right.width, 1282);
  ASSERT_TRUE(pair.has_gt());
  const cv::Mat raw = cv::imread(Aloe(1.0).gt_path, cv::IMREAD_GRAYSCALE);
  EXPECT_EQ(CountValidGt(pair.gt), static_cast<size_t>(cv::countNonZero(raw)));
  EXPECT_FLOAT_EQ(pair.gt.at(0, 500, 600), raw.at<uint8_t>(500, 600));
  for (float v : pair.left.data) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
}

TEST(StereoPair, HalfScaleHalvesSizesAndDisparities) {
  const StereoPair pair = LoadStereoPair(Aloe(0.5));
  EXPECT_EQ(pair.left.width, 641);
  EXPECT_EQ(pair.left.height, 555);
  EXPECT_EQ(pair.gt.width, 641);
  const cv::Mat raw = cv::imread(Aloe(1.0).gt_path, cv::IMREAD_GRAYSCALE);
  // Nearest neighbour at half size reads full-size pixel (2x, 2y); width ratio is 641/1282.
  for (int y : {100, 300, 500})
    for (int x : {100, 320, 600}) {
      EXPECT_FLOAT_EQ(pair.gt.at(0, y, x), raw.at<uint8_t>(2 * y, 2 * x) * 0.5f) << x << "," << y;
    }
}

TEST(StereoPair, MissingFileIsNamed) {
  StereoPairOptions o = Aloe(1.0);
  o.right_path = "/nonexistent/right.png";
  EXPECT_EQ(LoadError(o), "right image '/nonexistent/right.png': no such file");
}

TEST(StereoPair, CorruptImageIsNamed) {
  TempDir dir;
  const std::string bad = dir.File("corrupt.png");
  std::ofstream(bad) << "this is not a png";
  StereoPairOptions o = Aloe(1.0);
  o.left_path = bad;
  EXPECT_EQ(LoadError(o), "left image '" + bad + "': unreadable or corrupt image");
}

TEST(StereoPair, SizeMismatchIsNamed) {
  TempDir dir;
  const std::string small = dir.File("small.png");
  cv::imwrite(small, cv::Mat(100, 120, CV_8UC3, cv::Scalar(10, 20, 30)));
  StereoPairOptions o = Aloe(1.0);
  o.right_path = small;
  EXPECT_EQ(LoadError(o), "right image '" + small + "': size 120x100 differs from left image '" +
                              o.left_path + "' (1282x1110)");
  o = Aloe(1.0);
  o.gt_path = small;
  EXPECT_EQ(LoadError(o),
            "ground truth '" + small + "': size 120x100 differs from the left image's 1282x1110");
}

TEST(StereoPair, AllZeroGroundTruthIsRejected) {
  TempDir dir;
  const std::string zero = dir.File("zero.png");
  cv::imwrite(zero, cv::Mat(1110, 1282, CV_8UC1, cv::Scalar(0)));
  StereoPairOptions o = Aloe(1.0);
  o.gt_path = zero;
  EXPECT_EQ(LoadError(o), "ground truth '" + zero + "': no pixel has a known disparity (all zero)");
}

TEST(StereoPair, BadScaleIsRejected) {
  EXPECT_EQ(LoadError(Aloe(0.0)), "scale 0 must be in (0, 1]");
  EXPECT_EQ(LoadError(Aloe(1.5)), "scale 1.5 must be in (0, 1]");
}

TEST(StereoPair, SixteenBitGroundTruthUsesItsScale) {
  TempDir dir;
  const std::string left = dir.File("l.png"), right = dir.File("r.png"), gt = dir.File("gt.png");
  cv::imwrite(left, cv::Mat(32, 40, CV_8UC3, cv::Scalar(50, 60, 70)));
  cv::imwrite(right, cv::Mat(32, 40, CV_8UC3, cv::Scalar(50, 60, 70)));
  cv::Mat disp(32, 40, CV_16UC1, cv::Scalar(0));
  disp.at<uint16_t>(5, 7) = 256 * 12 + 128;  // 12.5 px in KITTI's encoding
  cv::imwrite(gt, disp);
  StereoPairOptions o{left, right, gt, 256.0, 1.0};
  const StereoPair pair = LoadStereoPair(o);
  EXPECT_FLOAT_EQ(pair.gt.at(0, 5, 7), 12.5f);
  EXPECT_EQ(CountValidGt(pair.gt), 1u);
  EXPECT_NEAR(pair.left.at(0, 0, 0), 70.0 / 255.0, 1e-6);  // channel 0 is red
}

}  // namespace
}  // namespace zdepth
