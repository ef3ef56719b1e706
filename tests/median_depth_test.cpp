// MedianDenseDepth (src/eval/median_depth.h) on two hand-made frames: the pooled known
// pixels, the lower median of an even count, and 0 = no GT excluded.

#include "src/eval/median_depth.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "src/image/image.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/kitti_png.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

class MedianDepthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = (fs::temp_directory_path() / ("median_depth_test_" + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Frame f of drive 0001 with the given depths (metres, 0 = none) in a 2x2 GT PNG.
  void WriteFrame(int f, std::initializer_list<float> depths) {
    char name[16];
    std::snprintf(name, sizeof(name), "%010d", f);
    const std::string dir = root_ + "/2011_09_26/2011_09_26_drive_0001_sync/proj_depth/groundtruth/image_02";
    fs::create_directories(dir);
    Image z(2, 2, 1);
    std::copy(depths.begin(), depths.end(), z.data.begin());
    kitti::WriteKittiDepthPng(dir + "/" + name + ".png", z);
    list_ << "2011_09_26/2011_09_26_drive_0001_sync/image_02/data/" << name
          << ".jpg 2011_09_26/2011_09_26_drive_0001_sync/image_03/data/" << name << ".jpg\n";
  }
  std::string WriteList() {
    const std::string path = root_ + "/train_files.txt";
    std::ofstream(path) << list_.str();
    return path;
  }

  std::string root_;
  std::ostringstream list_;
};

TEST_F(MedianDepthTest, LowerMedianOfThePooledKnownPixels) {
  // Known: 4, 10, 2.5 | 7, 30, 1.25 (0 excluded): sorted 1.25 2.5 4 7 10 30 -> lower median 4.
  WriteFrame(0, {4.0f, 0.0f, 10.0f, 2.5f});
  WriteFrame(1, {7.0f, 30.0f, 1.25f, 0.0f});
  const MedianDepth m = MedianDenseDepth(root_, WriteList());
  EXPECT_EQ(m.frames, 2);
  EXPECT_EQ(m.pixels, 6);
  EXPECT_DOUBLE_EQ(m.metres, 4.0);
}

TEST_F(MedianDepthTest, OddCountAndSubMetreCodes) {
  // 1/256 m steps are exact: 0.5, 0.75, 100.25 -> median 0.75.
  WriteFrame(3, {100.25f, 0.5f, 0.75f, 0.0f});
  EXPECT_DOUBLE_EQ(MedianDenseDepth(root_, WriteList()).metres, 0.75);
}

TEST_F(MedianDepthTest, NoGroundTruthAndMissingFilesAreErrors) {
  WriteFrame(0, {0.0f, 0.0f, 0.0f, 0.0f});
  EXPECT_THROW(MedianDenseDepth(root_, WriteList()), InputError);
  list_ << "2011_09_26/2011_09_26_drive_0001_sync/image_02/data/0000000009.jpg "
           "2011_09_26/2011_09_26_drive_0001_sync/image_03/data/0000000009.jpg\n";
  try {
    MedianDenseDepth(root_, WriteList());
    FAIL() << "a missing GT file must throw";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("0000000009.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace zdepth
