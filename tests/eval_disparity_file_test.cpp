// Disparity files of every format evaluate_disparity reads (src/io/pfm.h,
// src/io/disparity_file.h): PFM row order and byte order on hand-made bytes, the scales,
// Middlebury's inf = unknown, .npy ranks, and the errors naming the file.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/eval/disparity_metrics.h"
#include "src/io/disparity_file.h"
#include "src/io/disparity_png.h"
#include "src/io/pfm.h"
#include "src/io/stereo_pair.h"
#include "src/io/file_bytes.h"
#include "src/kitti/npy.h"

namespace zdepth {
namespace {

class DisparityFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (std::filesystem::temp_directory_path() / ("eval_disparity_file_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

std::string BigEndianFloat(float v) {
  unsigned char b[4];
  std::memcpy(b, &v, 4);
  return std::string{static_cast<char>(b[3]), static_cast<char>(b[2]), static_cast<char>(b[1]), static_cast<char>(b[0])};
}

TEST_F(DisparityFileTest, PfmRowsAreStoredBottomUp) {
  // A 2 x 2 big-endian file (positive scale): stored 1 2 / 3 4 is the bottom row first,
  // so the image is  row 0: 3 4,  row 1: 1 2.
  std::string bytes = "Pf\n2 2\n1.0\n";
  for (float v : {1.0f, 2.0f, 3.0f, 4.0f}) bytes += BigEndianFloat(v);
  WriteFileBytes(Path("be.pfm"), "PFM", bytes);
  const Image m = ReadPfm(Path("be.pfm"));
  EXPECT_EQ(m.data, (std::vector<float>{3, 4, 1, 2}));
  // Our writer (little-endian) round-trips, inf included.
  Image w(3, 2, 1);
  w.data = {0.5f, 1.5f, std::numeric_limits<float>::infinity(), 7, 8, 9};
  WritePfm(Path("le.pfm"), w);
  EXPECT_EQ(ReadPfm(Path("le.pfm")).data, w.data);
  // The disparity reader turns inf into 0 = unknown and divides by the scale.
  EXPECT_EQ(ReadDisparityFile(Path("le.pfm"), 0, "gt").data, (std::vector<float>{0.5f, 1.5f, 0, 7, 8, 9}));
  EXPECT_EQ(ReadDisparityFile(Path("le.pfm"), 2, "gt").data, (std::vector<float>{0.25f, 0.75f, 0, 3.5f, 4, 4.5f}));
}

TEST_F(DisparityFileTest, PngScalesByBitDepth) {
  Image d(2, 1, 1);
  d.data = {1.5f, 0.0f};
  WriteDisparityPng(Path("d16.png"), d);  // stores 384, 0
  EXPECT_EQ(ReadDisparityFile(Path("d16.png"), 0, "est").data, (std::vector<float>{1.5f, 0.0f}));  // / 256
  EXPECT_EQ(ReadDisparityFile(Path("d16.png"), 128, "est").data, (std::vector<float>{3.0f, 0.0f}));
  cv::Mat grey8(1, 2, CV_8UC1);
  grey8.at<unsigned char>(0, 0) = 40;
  grey8.at<unsigned char>(0, 1) = 0;
  cv::imwrite(Path("d8.png"), grey8);
  EXPECT_EQ(ReadDisparityFile(Path("d8.png"), 0, "gt").data, (std::vector<float>{40.0f, 0.0f}));  // / 1
  EXPECT_EQ(ReadDisparityFile(Path("d8.png"), 4, "gt").data, (std::vector<float>{10.0f, 0.0f}));
  cv::imwrite(Path("colour.png"), cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_NE(Message([&] { ReadDisparityFile(Path("colour.png"), 0, "estimate"); })
                .find("estimate '" + Path("colour.png") + "': not a single-channel"),
            std::string::npos);
}

TEST_F(DisparityFileTest, NpyOfOneMap) {
  Image d(2, 2, 1);
  d.data = {1, 2, 3, 4};
  kitti::WriteNpyFloatStack(Path("one.npy"), kitti::StackImages({d}));
  EXPECT_EQ(ReadDisparityFile(Path("one.npy"), 0, "est").data, d.data);
  kitti::WriteNpyFloatStack(Path("two.npy"), kitti::StackImages({d, d}));
  EXPECT_NE(Message([&] { ReadDisparityFile(Path("two.npy"), 0, "est"); }).find("holds 2 maps"), std::string::npos);
}

TEST_F(DisparityFileTest, BadFilesNameThemselves) {
  WriteFileBytes(Path("colour.pfm"), "PFM", "PF\n1 1\n-1\n" + std::string(12, '\0'));
  EXPECT_NE(Message([&] { ReadPfm(Path("colour.pfm")); }).find("3-channel"), std::string::npos);
  WriteFileBytes(Path("short.pfm"), "PFM", "Pf\n2 2\n-1\n" + std::string(12, '\0'));
  EXPECT_NE(Message([&] { ReadPfm(Path("short.pfm")); }).find("PFM '" + Path("short.pfm") + "': corrupt or truncated"),
            std::string::npos);
  WriteFileBytes(Path("bad.pfm"), "PFM", "Pf\n2 x\n-1\n");
  EXPECT_NE(Message([&] { ReadPfm(Path("bad.pfm")); }).find("corrupt or truncated"), std::string::npos);
  WriteFileBytes(Path("text.pfm"), "PFM", "hello");
  EXPECT_NE(Message([&] { ReadPfm(Path("text.pfm")); }).find("not a PFM file"), std::string::npos);
  EXPECT_NE(Message([&] { ReadDisparityFile(Path("x.tiff"), 0, "estimate"); }).find("unknown extension '.tiff'"),
            std::string::npos);
  EXPECT_NE(Message([&] { ReadDisparityFile(Path("missing.png"), 0, "estimate"); }).find("no such file"),
            std::string::npos);
}

TEST_F(DisparityFileTest, EvaluatorGivesTheMiddleburyFiguresOfAPfmEstimate) {
  // GT 2 px on 4 x 2, estimate 4 px except one pixel exact: errors 2 2 2 0 2 2 2 2 (px).
  //   bad0.5 = bad1 = 7/8 (2 > 1), bad2 = 0 (2 is not > 2), avgerr 14/8, rms sqrt(28/8),
  //   A90: the ceil(7.2) = 8th smallest = 2.
  Image gt(4, 2, 1, 2.0f), est(4, 2, 1, 4.0f);
  est.at(0, 0, 3) = 2.0f;
  WritePfm(Path("est.pfm"), est);
  WriteDisparityPng(Path("gt.png"), gt);
  const DisparityMetrics m =
      EvaluateDisparity(ReadDisparityFile(Path("est.pfm"), 0, "est"), ReadDisparityFile(Path("gt.png"), 0, "gt"));
  EXPECT_DOUBLE_EQ(m.bad05, 87.5);
  EXPECT_DOUBLE_EQ(m.bad1, 87.5);
  EXPECT_DOUBLE_EQ(m.bad2, 0.0);
  EXPECT_DOUBLE_EQ(m.avgerr, 14.0 / 8);
  EXPECT_DOUBLE_EQ(m.rms, std::sqrt(28.0 / 8));
  EXPECT_DOUBLE_EQ(m.a90, 2.0);
}

}  // namespace
}  // namespace zdepth
