// File layout, splits and the KITTI 2015 folder of a generated world (issue 10, sections 2
// and 5): every file of KITTI's raw layout exists and reads back through src/kitti; train
// and test drives are disjoint; eigen_test_files.txt is the test list; disp_occ_0 is
// f B / Z of the dense depth and disp_noc_0 the same without pixels hidden from the right
// camera; the rig has KITTI 2011_09_26's values.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "src/io/disparity_png.h"
#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/velodyne.h"
#include "src/world/kitti_rig.h"
#include "tests/synthetic_world_fixture.h"

namespace zdepth {
namespace {

using testing::KittiTempDir;
namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class SyntheticWorldLayout : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new KittiTempDir;
    world::WorldOptions o = testing::TinyWorldOptions(dir_->path());
    o.drives = 3;  // drives 1, 2 train + val, drive 3 test
    summary_ = world::GenerateWorld(o, nullptr);
  }
  static void TearDownTestSuite() { delete dir_; }
  static KittiTempDir* dir_;
  static world::WorldSummary summary_;
};
KittiTempDir* SyntheticWorldLayout::dir_ = nullptr;
world::WorldSummary SyntheticWorldLayout::summary_;

TEST_F(SyntheticWorldLayout, EveryFrameHasItsFilesInKittisRawLayout) {
  const std::string root = dir_->path();
  for (int d = 1; d <= 3; ++d)
    for (int f = 0; f < 3; ++f) {
      char id[16];
      std::snprintf(id, sizeof id, "%010d", f);
      const std::string drive = root + "/2011_09_26/2011_09_26_drive_000" + std::to_string(d) + "_sync/";
      for (const std::string& rel : std::vector<std::string>{"image_02/data/" + std::string(id) + ".jpg", "image_03/data/" + std::string(id) + ".jpg",
                                    "proj_depth/groundtruth/image_02/" + std::string(id) + ".png",
                                    "proj_depth/groundtruth/image_03/" + std::string(id) + ".png"})
        EXPECT_TRUE(fs::is_regular_file(drive + rel)) << drive + rel;
      // Scans for the test drive (what the evaluation reads), 16-byte records.
      const std::string scan = drive + "velodyne_points/data/" + id + ".bin";
      EXPECT_EQ(fs::is_regular_file(scan), d == 3) << scan;
      if (d == 3) {
        EXPECT_EQ(fs::file_size(scan) % 16, 0u);
      }
    }
  for (const char* f : {"README.md", "eigen_test_files.txt", "splits/train_files.txt", "splits/val_files.txt",
                        "splits/test_files.txt", "kitti2015/frames.txt"})
    EXPECT_TRUE(fs::is_regular_file(root + "/" + f)) << f;
  EXPECT_NE(Slurp(root + "/README.md").find("Seed 1"), std::string::npos);
}

TEST_F(SyntheticWorldLayout, SplitsAreDisjointByDriveAndCoverEveryFrame) {
  const std::string root = dir_->path();
  const auto train = kitti::ReadStereoList(root + "/splits/train_files.txt");
  const auto val = kitti::ReadStereoList(root + "/splits/val_files.txt");
  const auto test = kitti::ReadStereoList(root + "/splits/test_files.txt");
  EXPECT_EQ(train.size() + val.size(), 6u);
  EXPECT_EQ(test.size(), 3u);
  EXPECT_EQ(val.size(), 2u);  // frame 1 of each train drive (every 2nd frame)
  EXPECT_EQ(Slurp(root + "/eigen_test_files.txt"), Slurp(root + "/splits/test_files.txt"));
  std::set<std::string> train_drives, test_drives, lefts;
  for (const auto* list : {&train, &val})
    for (const auto& e : *list) {
      train_drives.insert(kitti::ParseKittiRawPath(e.left).drive);
      EXPECT_TRUE(lefts.insert(e.left).second) << e.left << " listed twice";
    }
  for (const auto& e : test) {
    const kitti::KittiRawFrame f = kitti::ParseKittiRawPath(e.left);
    test_drives.insert(f.drive);
    EXPECT_TRUE(lefts.insert(e.left).second) << e.left << " listed twice";
    EXPECT_EQ(e.right, kitti::ImagePath(f, 3));
    EXPECT_TRUE(fs::is_regular_file(kitti::ResolveDataPath(root, e.left)));
    EXPECT_TRUE(fs::is_regular_file(kitti::ResolveDataPath(root, kitti::VelodynePath(f))));
  }
  for (const std::string& d : test_drives) EXPECT_EQ(train_drives.count(d), 0u) << d << " is in train and test";
  EXPECT_EQ(train_drives.size(), 2u);
  EXPECT_EQ(test_drives.size(), 1u);
}

TEST_F(SyntheticWorldLayout, StereoDisparitiesAreFocalTimesBaselineOverDenseDepth) {
  const std::string root = dir_->path();
  ASSERT_EQ(summary_.stereo_frames, 3);
  const auto cam = kitti::ReadCamToCamCalibration(root + "/2011_09_26/calib_cam_to_cam.txt");
  const kitti::FocalBaseline fb = kitti::FocalLengthBaseline(cam.cameras[2].P_rect, cam.cameras[3].P_rect, 2);
  const auto test = kitti::ReadStereoList(root + "/splits/test_files.txt");
  long occluded = 0, known = 0;
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d_10.png", k);
    const Image occ = ReadDisparityPng(root + "/kitti2015/training/disp_occ_0/" + name);
    const Image noc = ReadDisparityPng(root + "/kitti2015/training/disp_noc_0/" + name);
    // Frame k of the 3 test frames (all of them are in the stereo folder).
    const kitti::KittiRawFrame f = kitti::ParseKittiRawPath(test[k].left);
    const Image depth = kitti::ReadKittiDepthPng(kitti::ResolveDataPath(root, kitti::GroundTruthDepthPath(f, 2)));
    ASSERT_EQ(occ.width, depth.width);
    for (std::size_t i = 0; i < depth.data.size(); ++i) {
      const double z = depth.data[i];
      if (z <= 0.0) {
        EXPECT_EQ(occ.data[i], 0.0f);
        continue;
      }
      // Both maps are quantised to 1/256 (m, px): the disparity of the stored depth is off
      // by at most f B (1/512) / z^2, plus 1/512 px of the disparity's own rounding.
      const double expected = fb.focal * fb.baseline / z;
      ASSERT_NEAR(occ.data[i], expected, fb.focal * fb.baseline / 512.0 / (z * z - z / 256.0) + 1.0 / 512.0 + 1e-6);
      if (noc.data[i] > 0.0f) {
        EXPECT_EQ(noc.data[i], occ.data[i]);
      }
      occluded += noc.data[i] == 0.0f;
      ++known;
    }
  }
  // The right camera sees behind the left one's occluders: some, not most, pixels are occluded.
  EXPECT_GT(occluded, known / 200);
  EXPECT_LT(occluded, known / 4);
}

TEST_F(SyntheticWorldLayout, ScansComeFromTheSixtyFourBeamScanner) {
  const auto test = kitti::ReadStereoList(dir_->path() + "/splits/test_files.txt");
  const auto scan = kitti::ReadVelodyneScan(
      kitti::ResolveDataPath(dir_->path(), kitti::VelodynePath(kitti::ParseKittiRawPath(test[0].left))));
  // 64 beams x 1440 azimuth steps of 0.25 degrees; nearly every beam returns in a street.
  EXPECT_GT(scan.size(), 64u * 1440u * 9 / 10);
  EXPECT_LE(scan.size(), 64u * 1440u);
  bool ahead = false, behind = false, left = false, right = false;
  for (const auto& p : scan) {
    const double range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    const double elevation = std::atan2(p.z, std::hypot(p.x, p.y)) * 180.0 / M_PI;
    ASSERT_LE(range, 120.5);
    ASSERT_GE(elevation, -25.0);
    ASSERT_LE(elevation, 2.05);
    ASSERT_GE(p.reflectance, 0.0f);
    ASSERT_LE(p.reflectance, 1.0f);
    ahead |= p.x > 10.0;
    behind |= p.x < -10.0;
    left |= p.y > 3.0;
    right |= p.y < -3.0;
  }
  EXPECT_TRUE(ahead && behind && left && right) << "the scan covers 360 degrees";
}

TEST(SyntheticWorldRig, KittiValuesAtFullSizeAndAConsistentRescale) {
  const kitti::CamToCamCalibration full = world::Kitti20110926CamToCam(1242, 375);
  const kitti::FocalBaseline fb = kitti::FocalLengthBaseline(full.cameras[2].P_rect, full.cameras[3].P_rect, 2);
  EXPECT_DOUBLE_EQ(fb.focal, 721.5377);
  EXPECT_NEAR(fb.baseline, (44.85728 + 339.5242) / 721.5377, 1e-9);
  EXPECT_NEAR(fb.baseline, 0.533, 0.001);
  EXPECT_GT((full.cameras[0].R_rect - Eigen::Matrix3d::Identity()).norm(), 0.01);
  // At 320 x 96 the image area keeps its field of view: u' - 0.5 = (320 / 1242) (u - 0.5).
  const kitti::CamToCamCalibration small = world::Kitti20110926CamToCam(320, 96);
  const double sx = 320.0 / 1242.0, sy = 96.0 / 375.0;
  EXPECT_NEAR(small.cameras[2].P_rect(0, 0), 721.5377 * sx, 1e-9);
  EXPECT_NEAR(small.cameras[2].P_rect(1, 1), 721.5377 * sy, 1e-9);
  EXPECT_NEAR(small.cameras[2].P_rect(0, 2), 0.5 + sx * (609.5593 - 0.5), 1e-9);
  EXPECT_EQ(small.cameras[2].S_rect, Eigen::Vector2d(320, 96));
  const kitti::VeloToCamCalibration velo = world::Kitti20110926VeloToCam();
  EXPECT_DOUBLE_EQ(velo.T(2), -2.717806e-01);
}

}  // namespace
}  // namespace zdepth
