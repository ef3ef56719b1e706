// Velodyne scans: the byte layout (little-endian float32 x, y, z, reflectance), write/read
// round trip, empty scans, and errors naming the file for missing and odd-sized files.

#include "src/kitti/velodyne.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "src/io/stereo_pair.h"
#include "tests/kitti_test_files.h"

namespace zdepth::kitti {
namespace {

using testing::ErrorOf;
using testing::KittiTempDir;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// IEEE-754 binary32, least significant byte first: 1.0 = 0x3F800000, -2.0 = 0xC0000000,
// 0.5 = 0x3F000000, 0.25 = 0x3E800000, 3.0 = 0x40400000.
const std::string kOnePoint("\x00\x00\x80\x3F" "\x00\x00\x00\xC0" "\x00\x00\x00\x3F" "\x00\x00\x80\x3E", 16);

TEST(KittiVelodyne, ReadsHandMadeLittleEndianRecords) {
  KittiTempDir dir;
  const std::string second("\x00\x00\x40\x40" "\x00\x00\x00\x00" "\x00\x00\x80\xBF" "\x00\x00\x00\x00", 16);
  const auto points = ReadVelodyneScan(dir.Write("scan.bin", kOnePoint + second));
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].x, 1.0f);
  EXPECT_EQ(points[0].y, -2.0f);
  EXPECT_EQ(points[0].z, 0.5f);
  EXPECT_EQ(points[0].reflectance, 0.25f);
  EXPECT_EQ(points[1].x, 3.0f);
  EXPECT_EQ(points[1].z, -1.0f);
}

TEST(KittiVelodyne, WritesTheSameBytesAndRoundTrips) {
  KittiTempDir dir;
  EXPECT_EQ(VelodyneScanBytes({{1.0f, -2.0f, 0.5f, 0.25f}}), kOnePoint);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<VelodynePoint> scan = {{12.5f, -3.25f, -1.7f, 0.3f}, {1e-30f, 1e30f, nan, 1.0f}, {0, 0, 0, 0}};
  const std::string path = dir.File("scan.bin");
  WriteVelodyneScan(path, scan);
  const auto back = ReadVelodyneScan(path);
  ASSERT_EQ(back.size(), scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    EXPECT_EQ(back[i].x, scan[i].x);
    EXPECT_EQ(back[i].y, scan[i].y);
    EXPECT_TRUE(back[i].z == scan[i].z || (std::isnan(back[i].z) && std::isnan(scan[i].z)));
    EXPECT_EQ(back[i].reflectance, scan[i].reflectance);
  }
  EXPECT_TRUE(ReadVelodyneScan(dir.Write("empty.bin", "")).empty());
  EXPECT_THROW(WriteVelodyneScan("/nonexistent/dir/scan.bin", scan), std::runtime_error);
}

TEST(KittiVelodyne, OddSizedTruncatedAndMissingFilesNameTheFile) {
  KittiTempDir dir;
  for (std::size_t size : {1u, 15u, 17u, 31u, 33u}) {
    const std::string bytes = (kOnePoint + kOnePoint + kOnePoint).substr(0, size);
    const std::string path = dir.Write("odd" + std::to_string(size) + ".bin", bytes);
    const std::string e = ErrorOf([&] { ReadVelodyneScan(path); });
    EXPECT_TRUE(Contains(e, "'" + path + "'") && Contains(e, "size " + std::to_string(size) + " bytes") &&
                Contains(e, "multiple of 16"))
        << e;
    EXPECT_THROW(ReadVelodyneScan(path), InputError);
  }
  const std::string missing = dir.File("0000000000.bin");
  const std::string e = ErrorOf([&] { ReadVelodyneScan(missing); });
  EXPECT_TRUE(Contains(e, missing) && Contains(e, "no such file")) << e;
}

}  // namespace
}  // namespace zdepth::kitti
