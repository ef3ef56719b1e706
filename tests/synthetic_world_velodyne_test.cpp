// Velodyne against dense depth (issue 10, section 5): the scans of a generated frame,
// projected by the KITTI readers (src/kitti) through P_rect_02 * R_rect_00 * [R|T] with
// camera-Z depth, agree with the dense ground truth at the pixels they hit; a reader that
// skips R_rect_00 or the velodyne-to-camera transform produces visibly wrong depth.
//
// Two sources of disagreement are not errors of the chain: the scanner's range noise (set
// to 0 here) and the sub-pixel offset between a point and the centre of the pixel it
// rounds to, where the dense map is sampled. On a slanted surface the latter is up to half
// the depth step between pixels (on the road 10 m ahead at 1242 px: 8 cm per row), so the
// comparison at the pixels is made where the dense depth is locally flat at the pixel
// scale (and, less tightly, at every hit pixel); the exact check interpolates the dense inverse depth at the point's projection.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <vector>

#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/velodyne.h"
#include "src/kitti/velodyne_depth.h"
#include "tests/synthetic_world_fixture.h"

namespace zdepth {
namespace {

using testing::KittiTempDir;

struct TestFrame {
  kitti::CamToCamCalibration cam;
  kitti::VeloToCamCalibration velo;
  std::vector<kitti::VelodynePoint> scan;
  Image depth;
};

// Generates a world with the given size and reads back frame 0 of the test drive.
TestFrame LoadGeneratedFrame(const KittiTempDir& dir, int width, int height) {
  world::WorldOptions o = testing::TinyWorldOptions(dir.path());
  o.width = width;
  o.height = height;
  o.frames = 1;
  o.velodyne_range_noise = 0.0;
  o.velodyne_azimuth_step = 0.09;  // the sensor's finest step: more hit pixels to compare
  o.stereo_frames = 0;
  world::GenerateWorld(o, nullptr);
  const std::vector<kitti::StereoListEntry> test = kitti::ReadStereoList(dir.File("splits/test_files.txt"));
  const kitti::KittiRawFrame f = kitti::ParseKittiRawPath(test.at(0).left);
  const std::string calib = dir.File(kitti::CalibrationDir(f));
  TestFrame t;
  t.cam = kitti::ReadCamToCamCalibration(calib + "/" + kitti::kCamToCamFileName);
  t.velo = kitti::ReadVeloToCamCalibration(calib + "/" + kitti::kVeloToCamFileName);
  t.scan = kitti::ReadVelodyneScan(dir.File(kitti::VelodynePath(f)));
  t.depth = kitti::ReadKittiDepthPng(dir.File(kitti::GroundTruthDepthPath(f, 2)));
  return t;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// True where the dense depth is known in the 3 x 3 neighbourhood and varies by less than
// tol metres from the centre: there a sub-pixel offset cannot change the depth by more.
bool LocallyFlat(const Image& depth, int x, int y, double tol) {
  if (x < 1 || y < 1 || x + 1 >= depth.width || y + 1 >= depth.height) return false;
  const double c = depth.at(0, y, x);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const double d = depth.at(0, y + dy, x + dx);
      if (d <= 0.0 || std::fabs(d - c) > tol) return false;
    }
  return c > 0.0;
}

// |velodyne camera-Z map - dense depth| at the hit pixels where the dense depth is flat
// (flat_tolerance metres; a negative tolerance keeps every hit pixel).
std::vector<double> PixelDifferences(const TestFrame& t, const kitti::Matrix34d& projection,
                                     double flat_tolerance = 0.02) {
  kitti::VelodyneDepthOptions options;
  options.depth = kitti::VelodyneDepthKind::kCameraZ;
  options.script_duplicate_aliasing = false;
  const Image map = kitti::VelodyneDepthMap(t.scan, projection, t.depth.width, t.depth.height, options);
  std::vector<double> diffs;
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const double v = map.at(0, y, x);
      const bool keep = flat_tolerance < 0.0 ? t.depth.at(0, y, x) > 0.0f : LocallyFlat(t.depth, x, y, flat_tolerance);
      if (v > 0.0 && keep) diffs.push_back(std::fabs(v - t.depth.at(0, y, x)));
    }
  return diffs;
}

kitti::Matrix34d Projection(const TestFrame& t) { return kitti::VelodyneToImageProjection(t.cam, t.velo, 2); }

// One full-size world (1 frame per drive) shared by the tests at 1242 x 375.
class SyntheticWorldVelodyne : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new KittiTempDir;
    frame_ = new TestFrame(LoadGeneratedFrame(*dir_, 1242, 375));
  }
  static void TearDownTestSuite() {
    delete frame_;
    delete dir_;
  }
  static KittiTempDir* dir_;
  static TestFrame* frame_;
};
KittiTempDir* SyntheticWorldVelodyne::dir_ = nullptr;
TestFrame* SyntheticWorldVelodyne::frame_ = nullptr;

TEST_F(SyntheticWorldVelodyne, CameraZDepthMapMatchesDenseDepthAtTheHitPixels) {
  const TestFrame& t = *frame_;
  ASSERT_GT(t.scan.size(), 100000u);
  const std::vector<double> diffs = PixelDifferences(t, Projection(t));
  ASSERT_GT(diffs.size(), 2000u);
  EXPECT_LT(Median(diffs), 0.02) << diffs.size() << " pixels";
  // Over every hit pixel, sub-pixel offsets included, the median stays under 2 cm too.
  const std::vector<double> all = PixelDifferences(t, Projection(t), -1.0);
  EXPECT_LT(Median(all), 0.02) << all.size() << " pixels";
  std::printf("median |diff| m: %.4f over %zu flat hit pixels, %.4f over all %zu hit pixels\n", Median(diffs),
              diffs.size(), Median(all), all.size());
}

TEST_F(SyntheticWorldVelodyne, SkippingRectOrTheVelodyneTransformGivesWrongDepth) {
  const TestFrame& t = *frame_;
  const double right = Median(PixelDifferences(t, Projection(t)));

  kitti::CamToCamCalibration no_rect = t.cam;
  no_rect.cameras[0].R_rect = Eigen::Matrix3d::Identity();
  const double skip_rect = Median(PixelDifferences(t, kitti::VelodyneToImageProjection(no_rect, t.velo, 2)));

  // A reader that only swaps the axes (x_cam = -y, y_cam = -z, z_cam = x), ignoring the
  // calibrated rotation and the 0.27 m offset of [R|T].
  kitti::VeloToCamCalibration axes_only = t.velo;
  axes_only.R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  axes_only.T.setZero();
  const double skip_velo = Median(PixelDifferences(t, kitti::VelodyneToImageProjection(t.cam, axes_only, 2)));

  kitti::VeloToCamCalibration no_translation = t.velo;
  no_translation.T.setZero();
  const double skip_t = Median(PixelDifferences(t, kitti::VelodyneToImageProjection(t.cam, no_translation, 2)));

  // Each skip must break the 2 cm agreement, and by a factor of 10 over the right chain.
  for (const double wrong : {skip_rect, skip_velo, skip_t}) {
    EXPECT_GT(wrong, 0.02);
    EXPECT_GT(wrong, 10.0 * right);
  }
  std::printf("median |diff| m: full chain %.4f, R_rect skipped %.4f, axes only %.4f, T skipped %.4f\n", right,
              skip_rect, skip_velo, skip_t);
}

// Interpolates the dense inverse depth (linear in the image on a plane) bilinearly at the
// point's exact projection (u, v), pixel i centred at u = i + 1; only inside one surface
// (the four pixels within 3 % of each other).
TEST_F(SyntheticWorldVelodyne, PointsAgreeWithDenseDepthAtTheirExactProjection) {
  const TestFrame& t = *frame_;
  const auto points =
      kitti::ProjectVelodyneScan(t.scan, Projection(t), t.depth.width, t.depth.height, kitti::VelodyneDepthKind::kCameraZ);
  std::vector<double> diffs;
  for (const kitti::ProjectedVelodynePoint& p : points) {
    const double x = p.u - 1.0, y = p.v - 1.0;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= t.depth.width || y0 + 1 >= t.depth.height || p.depth <= 0.0) continue;
    const double z[4] = {t.depth.at(0, y0, x0), t.depth.at(0, y0, x0 + 1), t.depth.at(0, y0 + 1, x0),
                         t.depth.at(0, y0 + 1, x0 + 1)};
    const double lo = *std::min_element(z, z + 4), hi = *std::max_element(z, z + 4);
    if (lo <= 0.0 || hi > 1.03 * lo) continue;
    const double ax = x - x0, ay = y - y0;
    const double inv = (1 - ay) * ((1 - ax) / z[0] + ax / z[1]) + ay * ((1 - ax) / z[2] + ax / z[3]);
    diffs.push_back(std::fabs(p.depth - 1.0 / inv));
  }
  ASSERT_GT(diffs.size(), 5000u);
  EXPECT_LT(Median(diffs), 0.02) << diffs.size() << " points";
  std::printf("median |diff| at the exact projection: %.4f m over %zu points\n", Median(diffs), diffs.size());
}

}  // namespace
}  // namespace zdepth
