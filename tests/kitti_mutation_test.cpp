// Fuzz-style robustness of every KITTI reader: a small valid fixture per reader is mutated
// 2,000 times (bit flips, truncation, insertion of random or format-significant bytes;
// fixed seed) and read from a file. Every outcome must be a valid result or a
// std::exception whose message names the file; no crash, hang or sanitizer report (this
// test is meant to run in the ASan + UBSan build too).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/npy.h"
#include "src/kitti/velodyne.h"
#include "src/kitti/velodyne_depth.h"
#include "tests/kitti_test_files.h"

namespace zdepth::kitti {
namespace {

using testing::KittiTempDir;

constexpr int kMutations = 2000;

class Mutator {
 public:
  explicit Mutator(unsigned seed) : rng_(seed) {}

  std::string Mutate(std::string bytes) {
    const int rounds = 1 + Uniform(3);
    for (int r = 0; r < rounds; ++r) {
      switch (Uniform(3)) {
        case 0: {  // flip 1..8 bits
          if (bytes.empty()) break;
          const int flips = 1 + Uniform(8);
          for (int i = 0; i < flips; ++i) bytes[Uniform(bytes.size())] ^= static_cast<char>(1 << Uniform(8));
          break;
        }
        case 1:  // truncate
          bytes.resize(Uniform(bytes.size() + 1));
          break;
        default: {  // insert 1..16 bytes, half of them characters the formats give meaning to
          static const char kSignificant[] = ":\n\r \t.e+-0123456789(),'\"{}\xff\x00";
          const std::size_t at = Uniform(bytes.size() + 1);
          std::string insert;
          const int n = 1 + Uniform(16);
          for (int i = 0; i < n; ++i) {
            insert += Uniform(2) ? kSignificant[Uniform(sizeof kSignificant - 1)] : static_cast<char>(Uniform(256));
          }
          bytes.insert(at, insert);
        }
      }
    }
    return bytes;
  }

 private:
  std::size_t Uniform(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  std::mt19937 rng_;
};

struct Outcomes {
  int valid = 0;
  int errors = 0;
};

// Feeds kMutations mutants of fixture to a reader and asserts that each failure is a
// std::exception naming the file. The reader gets (bytes, name): the bytes of the mutant
// for the in-memory parser (ReadX = whole-file read + ParseX), or nullptr to read the file
// `name` itself, which every 25th mutant does (the disk is slow and shared; the file stage
// is the same for every mutant and has its own tests).
using Reader = std::function<void(const std::string* bytes, const std::string& name)>;

Outcomes Fuzz(const std::string& fixture, const std::string& file_name, unsigned seed, const Reader& read) {
  KittiTempDir dir;
  Mutator mutator(seed);
  Outcomes outcomes;
  const std::string path = dir.File(file_name);
  read(nullptr, dir.Write(file_name, fixture));  // the fixture itself is valid
  read(&fixture, path);
  for (int i = 0; i < kMutations; ++i) {
    const std::string mutant = mutator.Mutate(fixture);
    const bool from_file = i % 25 == 0;
    if (from_file) dir.Write(file_name, mutant);
    try {
      read(from_file ? nullptr : &mutant, path);
      ++outcomes.valid;
    } catch (const std::exception& e) {
      ++outcomes.errors;
      const std::string message = e.what();
      if (message.find(path) == std::string::npos) {
        ADD_FAILURE() << "mutant " << i << ": error without the file name: " << message;
        return outcomes;
      }
    } catch (...) {
      ADD_FAILURE() << "mutant " << i << ": a non-std exception";
      return outcomes;
    }
    if (::testing::Test::HasFatalFailure()) {
      ADD_FAILURE() << "mutant " << i << " gave an invalid result";
      return outcomes;
    }
  }
  std::printf("%s: %d valid, %d clean errors\n", file_name.c_str(), outcomes.valid, outcomes.errors);
  return outcomes;
}

// libpng reports each corrupt chunk on stderr before OpenCV returns an empty image; 2,000
// such lines would bury the test log, so stderr goes to /dev/null while the PNG fuzz runs.
class SilencedStderr {
 public:
  SilencedStderr() : saved_(::dup(2)) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, 2);
      ::close(null);
    }
  }
  ~SilencedStderr() {
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }

 private:
  int saved_;
};

// KITTI's velodyne-to-camera transform and R_rect_00 with a 64 x 32 camera (f = 30 px),
// so that scan points land in a small image and each depth map stays cheap under ASan.
Matrix34d SmallKittiProjection() {
  CamToCamCalibration c2c = CamToCamFromFile(CalibrationFile::Parse(testing::KittiCamToCamText(), "c"));
  c2c.cameras[2].P_rect << 30, 0, 32, 0, 0, 30, 16, 0, 0, 0, 1, 0;
  return VelodyneToImageProjection(c2c, VeloToCamFromFile(CalibrationFile::Parse(testing::KittiVeloToCamText(), "v")), 2);
}

// Both depth kinds on a few points; every value must be a depth or 0.
void CheckDepthMaps(const std::vector<VelodynePoint>& scan, const Matrix34d& p, int w, int h) {
  for (VelodyneDepthKind kind : {VelodyneDepthKind::kVelodyneX, VelodyneDepthKind::kCameraZ}) {
    VelodyneDepthOptions options;
    options.depth = kind;
    const Image map = VelodyneDepthMap(scan, p, w, h, options);
    for (float v : map.data) ASSERT_FALSE(std::isnan(v) || v < 0.0f);
  }
}

TEST(KittiMutation, FileList) {
  const std::string fixture =
      "2011_09_26/2011_09_26_drive_0002_sync/image_02/data/0000000069.jpg "
      "2011_09_26/2011_09_26_drive_0002_sync/image_03/data/0000000069.jpg\r\n\n"
      "2011_09_28/2011_09_28_drive_0001_sync/image_02/data/0000000005.png\t"
      "2011_09_28/2011_09_28_drive_0001_sync/image_03/data/0000000005.png\n";
  const Outcomes o = Fuzz(fixture, "train_files.txt", 101, [](const std::string* bytes, const std::string& name) {
    const auto entries = bytes ? ParseStereoList(*bytes, name) : ReadStereoList(name);
    ASSERT_FALSE(entries.empty());
    int last_line = 0;
    for (const StereoListEntry& e : entries) {
      ASSERT_GT(e.line, last_line);
      last_line = e.line;
      for (const std::string* p : {&e.left, &e.right}) {
        ASSERT_FALSE(p->empty());
        ASSERT_EQ(p->find_first_of(" \t\r\n"), std::string::npos);
        try {
          ParseKittiRawPath(*p);
        } catch (const std::invalid_argument&) {
          // Not every valid list entry is a KITTI raw path; the parser must only fail cleanly.
        }
      }
    }
  });
  EXPECT_GT(o.valid, 0);
  EXPECT_GT(o.errors, 0);
}

TEST(KittiMutation, CamToCamCalibration) {
  const std::vector<VelodynePoint> scan = {{20, 1, -1, 0}, {10, 0, 0, 0}, {0.1f, 0, 0, 0}, {5, -2, 0.5f, 0}};
  const CalibrationFile v2c = CalibrationFile::Parse(testing::KittiVeloToCamText(), "v2c");
  const Outcomes o = Fuzz(testing::KittiCamToCamText(), "calib_cam_to_cam.txt", 202, [&](const std::string* bytes, const std::string& name) {
    const CalibrationFile file = bytes ? CalibrationFile::Parse(*bytes, name) : CalibrationFile::Read(name);
    const CamToCamCalibration c = CamToCamFromFile(file);
    for (const CameraCalibration& cam : c.cameras) ASSERT_TRUE(cam.P_rect.allFinite() && cam.R_rect.allFinite());
    FocalLengthBaseline(file, 2);  // may reject a non-positive focal length, naming the file
    CheckDepthMaps(scan, VelodyneToImageProjection(file, v2c, 2), 64, 32);
  });
  EXPECT_GT(o.valid, 0);
  EXPECT_GT(o.errors, 0);
}

TEST(KittiMutation, VeloToCamCalibration) {
  const std::vector<VelodynePoint> scan = {{20, 1, -1, 0}, {10, 0, 0, 0}, {0.1f, 0, 0, 0}, {5, -2, 0.5f, 0}};
  CalibrationFile c2c = CalibrationFile::Parse(testing::KittiCamToCamText(), "c2c");
  c2c.Set("P_rect_02", "30 0 32 0 0 30 16 0 0 0 1 0");  // the 64 x 32 camera of SmallKittiProjection
  const Outcomes o = Fuzz(testing::KittiVeloToCamText(), "calib_velo_to_cam.txt", 303, [&](const std::string* bytes, const std::string& name) {
    const CalibrationFile file = bytes ? CalibrationFile::Parse(*bytes, name) : CalibrationFile::Read(name);
    const VeloToCamCalibration v = VeloToCamFromFile(file);
    ASSERT_TRUE(v.R.allFinite() && v.T.allFinite());
    CheckDepthMaps(scan, VelodyneToImageProjection(c2c, file, 2), 64, 32);
  });
  EXPECT_GT(o.valid, 0);
  EXPECT_GT(o.errors, 0);
}

TEST(KittiMutation, VelodyneScan) {
  std::vector<VelodynePoint> points;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-40.0f, 40.0f);
  for (int i = 0; i < 48; ++i) points.push_back({coord(rng), coord(rng), coord(rng) / 10, 0.5f});
  const Matrix34d p = SmallKittiProjection();
  const Image fixture_map = VelodyneDepthMap(points, p, 64, 32);
  ASSERT_GT(std::count_if(fixture_map.data.begin(), fixture_map.data.end(), [](float v) { return v > 0.0f; }), 5);
  int expected_valid = 0;
  const Outcomes o = Fuzz(VelodyneScanBytes(points), "0000000000.bin", 404, [&](const std::string* bytes, const std::string& name) {
    const auto scan = bytes ? ParseVelodyneScan(*bytes, name) : ReadVelodyneScan(name);
    ++expected_valid;
    CheckDepthMaps(scan, p, 64, 32);
  });
  // A mutant is valid exactly when its size is a multiple of 16; the reader accepted
  // every such mutant (no spurious errors) and rejected the rest.
  EXPECT_EQ(o.valid, expected_valid - 2);  // minus the two reads of the fixture
  EXPECT_GT(o.valid, 0);
  EXPECT_GT(o.errors, 0);
}

TEST(KittiMutation, Npy) {
  NpyFloatStack s;
  s.count = 2;
  s.height = 3;
  s.width = 4;
  for (int i = 0; i < 24; ++i) s.data.push_back(0.01f * i);
  const Outcomes o = Fuzz(NpyFloatStackBytes(s), "disparities.npy", 505, [](const std::string* bytes, const std::string& name) {
    const NpyFloatStack r = bytes ? ParseNpyFloatStack(*bytes, name) : ReadNpyFloatStack(name);
    ASSERT_EQ(r.data.size(), static_cast<std::size_t>(r.count) * r.height * r.width);
    if (r.count > 0) {
      ASSERT_EQ(r.Slice(r.count - 1).data.size(), static_cast<std::size_t>(r.height) * r.width);
    }
  });
  EXPECT_GT(o.valid, 0);
  EXPECT_GT(o.errors, 0);
}

TEST(KittiMutation, DepthPng) {
  cv::Mat raw(8, 16, CV_16UC1);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) raw.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>((x * 997 + y * 131) % 20000);
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", raw, png));
  Outcomes o;
  SilencedStderr silenced;
  o = Fuzz(std::string(png.begin(), png.end()), "depth.png", 606, [](const std::string* bytes, const std::string& name) {
    const Image depth = bytes ? DecodeKittiDepthPng(*bytes, name) : ReadKittiDepthPng(name);
    ASSERT_EQ(depth.channels, 1);
    ASSERT_GT(depth.width, 0);
    for (float v : depth.data) ASSERT_TRUE(v >= 0.0f && v < 256.0f);
  });
  EXPECT_GT(o.valid, 0);
  EXPECT_GT(o.errors, 0);
}

}  // namespace
}  // namespace zdepth::kitti
