// PFM (src/io/pfm.h, which goes through OpenCV's codec) against bytes built by hand here,
// in both directions: hand-built bytes are read by ReadPfm and by cv::imread to the same
// floats; WritePfm's file is read by cv::imread and holds the hand-built raster; cv::imwrite's
// file is read by ReadPfm and holds the same raster. Also what pfm.h records of OpenCV:
// the 'PF' channel order (RGB in the file, BGR in memory; ReadPfm rejects 'PF'), the
// division by |scale|, a raster larger than OpenCV's 32 KiB read block, and truncated or
// corrupt files failing with the file's name.

#include "src/io/pfm.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/image/image.h"
#include "src/io/file_bytes.h"
#include "src/io/stereo_pair.h"
#include "tests/kitti_test_files.h"

namespace zdepth {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The 3 x 2 map of most tests, top row first; +inf is Middlebury's "unknown".
const std::vector<float> kTopDown = {0.5f, -2.0f, kInf, 0.0f, 4.25f, 1024.0f};
constexpr int kWidth = 3;
constexpr int kHeight = 2;

// The four bytes of v, least significant first, assembled from its bits (not from memory),
// so the test does not depend on the host's byte order.
std::string LittleEndian(float v) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  std::string out;
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xffu));
  return out;
}

std::string BigEndian(float v) {
  const std::string le = LittleEndian(v);
  return std::string(le.rbegin(), le.rend());
}

// A top-down map of the given width as a PFM raster: the bottom row first.
std::string BottomUpRaster(const std::vector<float>& top_down, int width, std::string (*encode)(float)) {
  const int height = static_cast<int>(top_down.size()) / width;
  std::string out;
  for (int y = height - 1; y >= 0; --y)
    for (int x = 0; x < width; ++x) out += encode(top_down[static_cast<std::size_t>(y) * width + x]);
  return out;
}

// A 1-channel float Mat's values, top row first.
std::vector<float> MatValues(const cv::Mat& m) {
  std::vector<float> values;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) values.push_back(m.at<float>(y, x));
  return values;
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

class PfmTest : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return dir_.File(name); }

  // Checks that ReadPfm and cv::imread both read path to expected (width x height, top row first).
  void ExpectBothRead(const std::string& path, const std::vector<float>& expected, int width, int height) const {
    const Image ours = ReadPfm(path);
    EXPECT_EQ(ours.width, width);
    EXPECT_EQ(ours.height, height);
    EXPECT_EQ(ours.channels, 1);
    EXPECT_EQ(ours.data, expected);
    const cv::Mat theirs = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(theirs.type(), CV_32FC1);
    EXPECT_EQ(theirs.cols, width);
    EXPECT_EQ(theirs.rows, height);
    EXPECT_EQ(MatValues(theirs), expected);
  }

  testing::KittiTempDir dir_;
};

TEST_F(PfmTest, HandBuiltLittleEndianBytesReadTheSameByUsAndByOpenCv) {
  // Middlebury's layout: scale -1 (little-endian), bottom row first, +inf for unknown.
  WriteFileBytes(Path("le.pfm"), "PFM", "Pf\n3 2\n-1\n" + BottomUpRaster(kTopDown, kWidth, LittleEndian));
  ExpectBothRead(Path("le.pfm"), kTopDown, kWidth, kHeight);
}

TEST_F(PfmTest, HandBuiltBigEndianBytesReadTheSameByUsAndByOpenCv) {
  // A positive scale is big-endian; Scene Flow-style "1.0" spelling of the scale.
  WriteFileBytes(Path("be.pfm"), "PFM", "Pf\n3 2\n1.0\n" + BottomUpRaster(kTopDown, kWidth, BigEndian));
  ExpectBothRead(Path("be.pfm"), kTopDown, kWidth, kHeight);
}

TEST_F(PfmTest, OurWriterWritesTheHandBuiltRasterAndOpenCvReadsIt) {
  Image map(kWidth, kHeight, 1);
  map.data = kTopDown;
  WritePfm(Path("ours.pfm"), map);
  const std::string bytes = ReadFileBytes(Path("ours.pfm"), "PFM");
  const std::string raster = BottomUpRaster(kTopDown, kWidth, LittleEndian);
  const std::string start = "Pf\n3 2\n";
  ASSERT_GT(bytes.size(), start.size() + raster.size() + 1);
  EXPECT_EQ(bytes.substr(0, start.size()), start);
  EXPECT_EQ(bytes.substr(bytes.size() - raster.size()), raster);
  // The scale line between them: negative (little-endian) of magnitude 1, ended by '\n'.
  const std::string scale_line = bytes.substr(start.size(), bytes.size() - raster.size() - start.size());
  ASSERT_FALSE(scale_line.empty());
  EXPECT_EQ(scale_line.back(), '\n');
  EXPECT_EQ(std::stod(scale_line.substr(0, scale_line.size() - 1)), -1.0) << scale_line;
  ExpectBothRead(Path("ours.pfm"), kTopDown, kWidth, kHeight);
}

TEST_F(PfmTest, OpenCvsWriterWritesTheHandBuiltRasterAndWeReadIt) {
  cv::Mat theirs(kHeight, kWidth, CV_32FC1);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) theirs.at<float>(y, x) = kTopDown[static_cast<std::size_t>(y) * kWidth + x];
  ASSERT_TRUE(cv::imwrite(Path("theirs.pfm"), theirs));
  const std::string bytes = ReadFileBytes(Path("theirs.pfm"), "PFM");
  const std::string raster = BottomUpRaster(kTopDown, kWidth, LittleEndian);
  ASSERT_GT(bytes.size(), raster.size());
  EXPECT_EQ(bytes.substr(0, 7), "Pf\n3 2\n");
  EXPECT_EQ(bytes.substr(bytes.size() - raster.size()), raster);
  const Image ours = ReadPfm(Path("theirs.pfm"));
  EXPECT_EQ(ours.width, kWidth);
  EXPECT_EQ(ours.height, kHeight);
  EXPECT_EQ(ours.data, kTopDown);
}

TEST_F(PfmTest, LargerThanOneOpenCvReadBlock) {
  // 101 x 83 floats = 33532 bytes of raster, past OpenCV's 32768-byte read block; every
  // value distinct, so a row or block boundary in the wrong place shows.
  const int width = 101, height = 83;
  std::vector<float> top_down;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) top_down.push_back(static_cast<float>(y * 1000 + x) + 0.25f);
  WriteFileBytes(Path("big.pfm"), "PFM", "Pf\n101 83\n-1\n" + BottomUpRaster(top_down, width, LittleEndian));
  ExpectBothRead(Path("big.pfm"), top_down, width, height);
  Image map(width, height, 1);
  map.data = top_down;
  WritePfm(Path("big_ours.pfm"), map);
  const std::string bytes = ReadFileBytes(Path("big_ours.pfm"), "PFM");
  const std::string raster = BottomUpRaster(top_down, width, LittleEndian);
  ASSERT_GT(bytes.size(), raster.size());
  EXPECT_EQ(bytes.substr(bytes.size() - raster.size()), raster);
  EXPECT_EQ(ReadPfm(Path("big_ours.pfm")).data, top_down);
}

TEST_F(PfmTest, ThreeChannelFilesAreRgbOpenCvsMatsBgrAndOursRejectsThem) {
  // One pixel R = 1, G = 2, B = 3 in the file.
  WriteFileBytes(Path("rgb.pfm"), "PFM", "PF\n1 1\n-1\n" + LittleEndian(1.0f) + LittleEndian(2.0f) + LittleEndian(3.0f));
  const cv::Mat bgr = cv::imread(Path("rgb.pfm"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bgr.type(), CV_32FC3);
  EXPECT_EQ(bgr.at<cv::Vec3f>(0, 0)[0], 3.0f);  // B
  EXPECT_EQ(bgr.at<cv::Vec3f>(0, 0)[1], 2.0f);  // G
  EXPECT_EQ(bgr.at<cv::Vec3f>(0, 0)[2], 1.0f);  // R
  EXPECT_NE(Message([&] { ReadPfm(Path("rgb.pfm")); }).find("PFM '" + Path("rgb.pfm") + "': 3-channel"), std::string::npos);
  // cv::imwrite turns a BGR Mat (B = 30, G = 20, R = 10) back into R G B in the file.
  ASSERT_TRUE(cv::imwrite(Path("bgr.pfm"), cv::Mat(1, 1, CV_32FC3, cv::Scalar(30, 20, 10))));
  const std::string bytes = ReadFileBytes(Path("bgr.pfm"), "PFM");
  const std::string rgb = LittleEndian(10.0f) + LittleEndian(20.0f) + LittleEndian(30.0f);
  ASSERT_GT(bytes.size(), rgb.size());
  EXPECT_EQ(bytes.substr(0, 7), "PF\n1 1\n");
  EXPECT_EQ(bytes.substr(bytes.size() - rgb.size()), rgb);
  // Our writer takes 1-channel maps only.
  EXPECT_THROW(WritePfm(Path("colour.pfm"), Image(1, 1, 3)), std::runtime_error);
}

TEST_F(PfmTest, ValuesAreDividedByTheScaleMagnitude) {
  // OpenCV applies |scale| (pfm.h); Middlebury's and our files have |scale| = 1.
  WriteFileBytes(Path("half.pfm"), "PFM", "Pf\n2 1\n-2\n" + LittleEndian(3.0f) + LittleEndian(kInf));
  ExpectBothRead(Path("half.pfm"), {1.5f, kInf}, 2, 1);
}

TEST_F(PfmTest, TruncatedOrCorruptFilesFailNamingTheFile) {
  const std::string raster = BottomUpRaster(kTopDown, kWidth, LittleEndian);
  const auto corrupt = [&](const std::string& name) {
    return Message([&] { ReadPfm(Path(name)); }).find("PFM '" + Path(name) + "': corrupt or truncated") != std::string::npos;
  };
  // 20 of the 24 data bytes.
  WriteFileBytes(Path("short.pfm"), "PFM", "Pf\n3 2\n-1\n" + raster.substr(0, 20));
  EXPECT_TRUE(cv::imread(Path("short.pfm"), cv::IMREAD_UNCHANGED).empty());
  EXPECT_TRUE(corrupt("short.pfm")) << Message([&] { ReadPfm(Path("short.pfm")); });
  // The header cut inside the size.
  WriteFileBytes(Path("cut.pfm"), "PFM", "Pf\n3");
  EXPECT_TRUE(corrupt("cut.pfm")) << Message([&] { ReadPfm(Path("cut.pfm")); });
  // Scale 0 (no byte order), a zero width, a height that is not a number.
  WriteFileBytes(Path("scale0.pfm"), "PFM", "Pf\n3 2\n0\n" + raster);
  EXPECT_TRUE(corrupt("scale0.pfm")) << Message([&] { ReadPfm(Path("scale0.pfm")); });
  WriteFileBytes(Path("width0.pfm"), "PFM", "Pf\n0 2\n-1\n" + raster);
  EXPECT_TRUE(corrupt("width0.pfm")) << Message([&] { ReadPfm(Path("width0.pfm")); });
  WriteFileBytes(Path("x.pfm"), "PFM", "Pf\n3 x\n-1\n" + raster);
  EXPECT_TRUE(corrupt("x.pfm")) << Message([&] { ReadPfm(Path("x.pfm")); });
  // Not a PFM at all, an empty file, and no file.
  WriteFileBytes(Path("text.pfm"), "PFM", "hello");
  EXPECT_NE(Message([&] { ReadPfm(Path("text.pfm")); }).find("PFM '" + Path("text.pfm") + "': not a PFM file"),
            std::string::npos);
  WriteFileBytes(Path("empty.pfm"), "PFM", "");
  EXPECT_NE(Message([&] { ReadPfm(Path("empty.pfm")); }).find("not a PFM file"), std::string::npos);
  EXPECT_NE(Message([&] { ReadPfm(Path("missing.pfm")); }).find("PFM '" + Path("missing.pfm") + "': no such file"),
            std::string::npos);
}

}  // namespace
}  // namespace zdepth
