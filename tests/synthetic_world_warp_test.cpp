// Warp (issue 10, section 5): in a jitter-free world, image_03 warped into image_02 with
// the ground-truth disparity f B / Z reproduces image_02 on the pixels the right camera
// sees, far better than the identity warp (disparity 0) does. Read through the KITTI 2015
// folder (lossless PNG images, disp_noc_0), with the project's one horizontal sampler.
// Sensor noise is off as well as the right camera's jitter, so that what is left is the
// geometry: resampling of texture at the pixel scale, anti-aliased edges and the 2.7 mm
// vertical offset between the rectified cameras' centres in P_rect.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "src/image/warp_error.h"
#include "src/io/disparity_png.h"
#include "src/io/stereo_pair.h"
#include "tests/synthetic_world_fixture.h"

namespace zdepth {
namespace {

using testing::KittiTempDir;

struct WarpErrors {
  double with_gt = 0.0, with_zero = 0.0;
  long pixels = 0;
};

WarpErrors MeasureWarp(const std::string& root, int stereo_frames) {
  WarpErrors e;
  for (int k = 0; k < stereo_frames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d_10.png", k);
    const std::string base = root + "/kitti2015/training/";
    const Image left = LoadImageFile(base + "image_2/" + name, "left image");
    const Image right = LoadImageFile(base + "image_3/" + name, "right image");
    const Image noc = ReadDisparityPng(base + "disp_noc_0/" + name);
    for (int y = 0; y < left.height; ++y)
      for (int x = 0; x < left.width; ++x) {
        const double d = noc.at(0, y, x);
        if (d <= 0.0 || x - d < 0.0) continue;
        const std::vector<double> target = PixelValues(left, x, y);
        e.with_gt += WarpAbsError<double>(right, target.data(), y, x - d);
        e.with_zero += WarpAbsError<double>(right, target.data(), y, static_cast<double>(x));
        ++e.pixels;
      }
  }
  e.with_gt /= e.pixels;
  e.with_zero /= e.pixels;
  return e;
}

TEST(SyntheticWorldWarp, GroundTruthDisparityReproducesTheLeftImage) {
  KittiTempDir dir;
  world::WorldOptions o = testing::TinyWorldOptions(dir.path());
  o.right_photometric_jitter = 0.0;
  o.noise.shot = 0.0;
  o.noise.read = 0.0;
  o.format = "png";
  o.velodyne = "test";
  const world::WorldSummary s = world::GenerateWorld(o, nullptr);
  ASSERT_EQ(s.stereo_frames, 3);
  const WarpErrors e = MeasureWarp(dir.path(), s.stereo_frames);
  std::printf("mean |I_2 - warped I_3| over %ld non-occluded pixels: %.4f with f B / Z, %.4f with 0\n", e.pixels,
              e.with_gt, e.with_zero);
  ASSERT_GT(e.pixels, 3 * 320 * 96 / 2);
  EXPECT_LT(e.with_gt, 0.25 * e.with_zero);
  EXPECT_LT(e.with_gt, 0.015);  // about 4 of 255 levels
}

}  // namespace
}  // namespace zdepth
