// Focal length and baseline from P_rect_02 / P_rect_03 as the Eigen-split evaluation
// computes them (b_k = P(0,3) / -P(0,0), baseline = b3 - b2), and the stereo split's table.

#include "src/kitti/focal_baseline.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "src/io/stereo_pair.h"
#include "tests/kitti_test_files.h"

namespace zdepth::kitti {
namespace {

Eigen::Matrix<double, 3, 4> Projection(double f, double tx) {
  Eigen::Matrix<double, 3, 4> p;
  p << f, 0, 600, tx, 0, f, 170, 0, 0, 0, 1, 0;
  return p;
}

TEST(KittiFocalBaseline, EachCameraOffsetIsDividedByItsOwnFocal) {
  // Camera 2 at x = -0.1 m (P(0,3) = 500 * 0.1), camera 3 at +0.4 m with another focal
  // (P(0,3) = -400 * 0.4): baseline 0.5 m, focal of the evaluated camera.
  const FocalBaseline left = FocalLengthBaseline(Projection(500, 50), Projection(400, -160), 2);
  EXPECT_DOUBLE_EQ(left.focal, 500.0);
  EXPECT_DOUBLE_EQ(left.baseline, 0.5);
  const FocalBaseline right = FocalLengthBaseline(Projection(500, 50), Projection(400, -160), 3);
  EXPECT_DOUBLE_EQ(right.focal, 400.0);
  EXPECT_DOUBLE_EQ(right.baseline, 0.5);
  EXPECT_THROW(FocalLengthBaseline(Projection(500, 50), Projection(400, -160), 1), std::invalid_argument);
  EXPECT_THROW(FocalLengthBaseline(Projection(0, 50), Projection(400, -160), 2), std::invalid_argument);
}

TEST(KittiFocalBaseline, KittiRawValues) {
  const CalibrationFile c2c = CalibrationFile::Parse(testing::KittiCamToCamText(), "c2c");
  const FocalBaseline fb = FocalLengthBaseline(c2c, 2);
  EXPECT_DOUBLE_EQ(fb.focal, 721.5377);
  // (339.5242 + 44.85728) / 721.5377 = 0.53272542...
  EXPECT_NEAR(fb.baseline, 384.38148 / 721.5377, 1e-15);
  EXPECT_NEAR(fb.baseline, 0.5327254, 1e-7);

  const CalibrationFile zero = CalibrationFile::Parse(
      "P_rect_02: 0 0 0 1 0 0 0 0 0 0 1 0\nP_rect_03: 700 0 0 1 0 0 0 0 0 0 1 0\n", "/calib/zero.txt");
  const std::string e = testing::ErrorOf([&] { FocalLengthBaseline(zero, 2); });
  EXPECT_NE(e.find("'/calib/zero.txt'"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'P_rect_02'"), std::string::npos) << e;
  EXPECT_THROW(FocalLengthBaseline(CalibrationFile::Parse("P_rect_02: 1 2\n", "x"), 2), InputError);
}

TEST(KittiFocalBaseline, StereoSplitFocalTable) {
  EXPECT_DOUBLE_EQ(KittiStereoFocalForWidth(1242), 721.5377);
  EXPECT_DOUBLE_EQ(KittiStereoFocalForWidth(1241), 718.856);
  EXPECT_DOUBLE_EQ(KittiStereoFocalForWidth(1224), 707.0493);
  EXPECT_DOUBLE_EQ(KittiStereoFocalForWidth(1238), 718.3351);
  EXPECT_THROW(KittiStereoFocalForWidth(1240), std::invalid_argument);
  EXPECT_DOUBLE_EQ(kKittiStereoBaseline, 0.54);
}

}  // namespace
}  // namespace zdepth::kitti
