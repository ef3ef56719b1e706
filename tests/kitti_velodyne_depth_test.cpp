// The velodyne depth map against values worked out by hand from the evaluation script's
// rules (src/kitti/velodyne_depth.h, quirks 1-7), on a hand-made rig whose arithmetic is
// exact in binary, and one point through KITTI's real 2011_09_26 calibration.
//
// Hand-made rig: velodyne -> camera R = [[0,-1,0],[0,0,-1],[1,0,0]] (camera X = -y,
// Y = -z, Z = x), T = (0, 0, -0.25), R_rect_00 = I, P_rect_02 = [[4,0,4,0],[0,4,3,0],[0,0,1,0]].
// So P = [[4,-4,0,-1],[3,0,-4,-0.75],[1,0,0,-0.25]]:
//   u = (4x - 4y - 1) / (x - 0.25),  v = (3x - 4z - 0.75) / (x - 0.25),  camera Z = x - 0.25.
// Image 8 x 6.

#include "src/kitti/velodyne_depth.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "tests/kitti_test_files.h"

namespace zdepth::kitti {
namespace {

constexpr int kW = 8;
constexpr int kH = 6;

Matrix34d HandRig() {
  CamToCamCalibration c2c;
  c2c.cameras[0].R_rect = Eigen::Matrix3d::Identity();
  c2c.cameras[2].P_rect << 4, 0, 4, 0, 0, 4, 3, 0, 0, 0, 1, 0;
  VeloToCamCalibration v2c;
  v2c.R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  v2c.T << 0, 0, -0.25;
  return VelodyneToImageProjection(c2c, v2c, 2);
}

// Point -> (u, v) by the formulas above; pixel (round_half_even - 1):
const std::vector<VelodynePoint> kScene = {
    {2.25f, -0.5f, 0.25f, 0.9f},   // A: u 5, v 2.5 (-> 2) -> (row 1, col 4), x 2.25
    {1.25f, -0.25f, 0.125f, 0.9f}, // B: u 5, v 2.5 -> (1, 4), x 1.25: the nearest of three
    {4.25f, -1.0f, 0.5f, 0.9f},    // C: u 5, v 2.5 -> (1, 4), x 4.25: the last one
    {-1.0f, -0.625f, 0.0f, 0.9f},  // D: x < 0, dropped (would be u 2, v 3 -> (2, 1))
    {0.125f, 0.0625f, 0.0f, 0.9f}, // E: 0 <= x < 0.25, behind the camera (Z -0.125): u 6, v 3 -> (2, 5)
    {2.25f, 0.25f, 0.0f, 0.9f},    // F: u 3.5 (-> 4), v 3 -> (2, 3)
    {2.25f, 1.75f, 0.0f, 0.9f},    // G: u 0.5 (-> 0), col -1: dropped (half-up would give col 0)
    {2.25f, 0.75f, -0.5f, 0.9f},   // H: u 2.5 (-> 2), v 4 -> (3, 1) (half-up would give col 2)
    {1.25f, -1.1f, -0.85f, 0.9f},  // I: u 8.4, v 6.4 -> (5, 7): the last column and row
    {1.25f, -1.15f, 0.0f, 0.9f},   // J: u 8.6 -> col 8 = W: dropped
    {1.25f, 0.0f, -0.9f, 0.9f},    // K: v 6.6 -> row 6 = H: dropped
    {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 0.9f},  // dropped
    {std::numeric_limits<float>::infinity(), 0.0f, 0.0f, 0.9f},   // u = inf / inf: dropped
    {5.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.9f},  // dropped
};

int CountNonZero(const Image& map) {
  int n = 0;
  for (float v : map.data) n += v != 0.0f;
  return n;
}

TEST(KittiVelodyneDepth, ProjectionIsPrectTimesRrectTimesVeloToCam) {
  Matrix34d expected;
  expected << 4, -4, 0, -1, 3, 0, -4, -0.75, 1, 0, 0, -0.25;
  EXPECT_EQ(HandRig(), expected);
  // The file overload reads the same four keys.
  const CalibrationFile c2c = CalibrationFile::Parse("R_rect_00: 1 0 0 0 1 0 0 0 1\nP_rect_02: 4 0 4 0 0 4 3 0 0 0 1 0\n", "c");
  const CalibrationFile v2c = CalibrationFile::Parse("R: 0 -1 0 0 0 -1 1 0 0\nT: 0 0 -0.25\n", "v");
  EXPECT_EQ(VelodyneToImageProjection(c2c, v2c, 2), expected);
}

TEST(KittiVelodyneDepth, VelodyneXDepthWithHandComputedPixels) {
  const Image map = VelodyneDepthMap(kScene, HandRig(), kW, kH);
  ASSERT_EQ(map.width, kW);
  ASSERT_EQ(map.height, kH);
  EXPECT_EQ(map.at(0, 1, 4), 1.25f);   // A, B, C share it: the nearest (B), not the last (C)
  EXPECT_EQ(map.at(0, 2, 5), 0.125f);  // E: behind the camera but x >= 0, kept
  EXPECT_EQ(map.at(0, 2, 3), 2.25f);   // F: 3.5 rounds to 4
  EXPECT_EQ(map.at(0, 3, 1), 2.25f);   // H: 2.5 rounds to 2
  EXPECT_EQ(map.at(0, 3, 2), 0.0f);
  EXPECT_EQ(map.at(0, 2, 0), 0.0f);    // G: 0.5 rounds to 0, column -1
  EXPECT_EQ(map.at(0, 2, 1), 0.0f);    // D: x < 0
  EXPECT_EQ(map.at(0, 5, 7), 1.25f);   // I
  EXPECT_EQ(CountNonZero(map), 5);     // J, K and the non-finite points land nowhere
}

TEST(KittiVelodyneDepth, CameraZDepthClampsBehindCameraPointsToZero) {
  VelodyneDepthOptions options;
  options.depth = VelodyneDepthKind::kCameraZ;
  const Image map = VelodyneDepthMap(kScene, HandRig(), kW, kH, options);
  EXPECT_EQ(map.at(0, 1, 4), 1.0f);  // B: Z = 1.25 - 0.25
  EXPECT_EQ(map.at(0, 2, 5), 0.0f);  // E: Z = -0.125 < 0 -> 0
  EXPECT_EQ(map.at(0, 2, 3), 2.0f);
  EXPECT_EQ(map.at(0, 3, 1), 2.0f);
  EXPECT_EQ(map.at(0, 5, 7), 1.0f);
  EXPECT_EQ(CountNonZero(map), 4);

  // A behind-camera point E' = (0.125, 0.03125, -0.015625) also lands on (1, 4)
  // (u = (0.5 - 0.125 - 1) / -0.125 = 5, v = (0.375 + 0.0625 - 0.75) / -0.125 = 2.5): with
  // camera Z it wins the minimum (-0.125) and the pixel is then cleared; with velodyne x
  // it wins with 0.125.
  std::vector<VelodynePoint> scene = kScene;
  scene.push_back({0.125f, 0.03125f, -0.015625f, 0.9f});
  EXPECT_EQ(VelodyneDepthMap(scene, HandRig(), kW, kH, options).at(0, 1, 4), 0.0f);
  EXPECT_EQ(VelodyneDepthMap(scene, HandRig(), kW, kH).at(0, 1, 4), 0.125f);
}

TEST(KittiVelodyneDepth, KeptPointsInScanOrder) {
  const auto kept = ProjectVelodyneScan(kScene, HandRig(), kW, kH);
  const int expected_index[] = {0, 1, 2, 4, 5, 7, 8};
  const int expected_row[] = {1, 1, 1, 2, 2, 3, 5};
  const int expected_col[] = {4, 4, 4, 5, 3, 1, 7};
  ASSERT_EQ(kept.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(kept[i].index, expected_index[i]);
    EXPECT_EQ(kept[i].row, expected_row[i]);
    EXPECT_EQ(kept[i].col, expected_col[i]);
  }
  EXPECT_DOUBLE_EQ(kept[4].u, 3.5);
  EXPECT_DOUBLE_EQ(kept[0].v, 2.5);
}

// The script's linear index row * (W - 1) + col - 1 makes (row 0, col 7) and (row 1, col 0)
// one index (6). P1 = (5.25, -5, 2.5): u 8, v 1 -> (0, 7), x 5.25. P2 = (3.25, 2.25, 0.75):
// u 1, v 2 -> (1, 0), x 3.25. P3 = (4.25, 3, 1): u 1, v 2 -> (1, 0), x 4.25.
TEST(KittiVelodyneDepth, ScriptDuplicateIndexAliasesRowEnds) {
  const VelodynePoint p1{5.25f, -5.0f, 2.5f, 0}, p2{3.25f, 2.25f, 0.75f, 0}, p3{4.25f, 3.0f, 1.0f, 0};
  // P1 first: its pixel (0, 7) receives the minimum of the index group (P2's 3.25), and
  // (1, 0) keeps its last point (P3, 4.25), not its nearest.
  Image map = VelodyneDepthMap({p1, p2, p3}, HandRig(), kW, kH);
  EXPECT_EQ(map.at(0, 0, 7), 3.25f);
  EXPECT_EQ(map.at(0, 1, 0), 4.25f);
  // P2 first: (1, 0) gets the minimum 3.25, (0, 7) keeps P1's 5.25.
  map = VelodyneDepthMap({p2, p3, p1}, HandRig(), kW, kH);
  EXPECT_EQ(map.at(0, 0, 7), 5.25f);
  EXPECT_EQ(map.at(0, 1, 0), 3.25f);
  // Without the aliasing: each pixel its own nearest point.
  VelodyneDepthOptions per_pixel;
  per_pixel.script_duplicate_aliasing = false;
  map = VelodyneDepthMap({p1, p2, p3}, HandRig(), kW, kH, per_pixel);
  EXPECT_EQ(map.at(0, 0, 7), 5.25f);
  EXPECT_EQ(map.at(0, 1, 0), 3.25f);
  EXPECT_EQ(CountNonZero(map), 2);
}

TEST(KittiVelodyneDepth, RoundHalfEvenIsNumpysRound) {
  const double in[] = {0.5, 1.5, 2.5, -0.5, -1.5, -2.5, 2.4999999, 2.5000001, 3.0, -7.0};
  const double out[] = {0.0, 2.0, 2.0, -0.0, -2.0, -2.0, 2.0, 3.0, 3.0, -7.0};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(RoundHalfEven(in[i]), out[i]) << in[i];
  EXPECT_TRUE(std::isnan(RoundHalfEven(std::numeric_limits<double>::quiet_NaN())));
}

// One point through KITTI's 2011_09_26 calibration, worked out with the published
// matrices: (20, 1, -1) -> camera (-0.85275, 1.22035, 19.71818) -> rectified
// (-0.98748, 1.14433, 19.71645) -> u 575.6166, v 214.7128 -> (row 214, col 575), camera-2
// Z = p2 = 19.7191939. Without R_rect_00 it would land at u 580.55, v 217.49 -> (216, 580).
// And (10, 0, 0) -> u 613.964, v 175.007 -> (174, 613), Z 9.7300670: x exceeds Z by 0.2699 m.
TEST(KittiVelodyneDepth, KittiCalibrationPointWorkedByHand) {
  const CalibrationFile c2c = CalibrationFile::Parse(testing::KittiCamToCamText(), "c2c");
  const CalibrationFile v2c = CalibrationFile::Parse(testing::KittiVeloToCamText(), "v2c");
  const Matrix34d p = VelodyneToImageProjection(c2c, v2c, 2);
  EXPECT_EQ(p, VelodyneToImageProjection(CamToCamFromFile(c2c), VeloToCamFromFile(v2c), 2));
  const std::vector<VelodynePoint> scan = {{20.0f, 1.0f, -1.0f, 0.5f}, {10.0f, 0.0f, 0.0f, 0.5f}};
  const Image x = VelodyneDepthMap(scan, p, 1242, 375);
  EXPECT_EQ(x.at(0, 214, 575), 20.0f);
  EXPECT_EQ(x.at(0, 216, 580), 0.0f);
  EXPECT_EQ(x.at(0, 174, 613), 10.0f);
  EXPECT_EQ(CountNonZero(x), 2);
  VelodyneDepthOptions z_options;
  z_options.depth = VelodyneDepthKind::kCameraZ;
  const Image z = VelodyneDepthMap(scan, p, 1242, 375, z_options);
  EXPECT_NEAR(z.at(0, 214, 575), 19.7191939, 2e-6);
  EXPECT_NEAR(z.at(0, 174, 613), 9.7300670, 2e-6);
  EXPECT_NEAR(x.at(0, 174, 613) - z.at(0, 174, 613), 0.26993, 1e-5);
}

TEST(KittiVelodyneDepth, RejectsBadSizesAndCameras) {
  EXPECT_THROW(VelodyneDepthMap(kScene, HandRig(), 0, kH), std::invalid_argument);
  EXPECT_THROW(VelodyneDepthMap(kScene, HandRig(), kW, -1), std::invalid_argument);
  EXPECT_THROW(VelodyneToImageProjection(CamToCamCalibration{}, VeloToCamCalibration{}, 4), std::invalid_argument);
  EXPECT_EQ(CountNonZero(VelodyneDepthMap({}, HandRig(), kW, kH)), 0);
}

}  // namespace
}  // namespace zdepth::kitti
