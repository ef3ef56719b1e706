// The real-camera effects of the synthetic world (src/world/camera_effects.h, shading.h,
// issue 25): each is the identity at strength 0, follows its documented formula otherwise
// (values derived here by hand, not read back from the code), and in a generated world
// changes the images but never the geometry.

#include "src/world/camera_effects.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "src/world/photometric_camera.h"
#include "src/world/ray_caster.h"
#include "src/world/shading.h"
#include "src/world/street_scene.h"
#include "src/world/synthetic_kitti_world.h"
#include "tests/child_process.h"
#include "tests/synthetic_world_fixture.h"

namespace zdepth::world {
namespace {

Image Uniform(int w, int h, float v) { return Image(w, h, 3, v); }

TEST(CameraEffectsAutoExposure, StrengthZeroKeepsTheSharedExposure) {
  const StereoExposure e = AutoExposure(1.3, 0.1, 0.4, 0.0, 2.0, -1.0);
  EXPECT_EQ(e.left, 1.3);
  EXPECT_EQ(e.right, 1.3);
}

TEST(CameraEffectsAutoExposure, FullStrengthEqualisesTheMeteredLevelsAroundTheirGeometricMean) {
  // Meterings 0.1 and 0.4: their geometric mean is 0.2, so the left exposure doubles and the
  // right one halves; then both cameras see 0.2 x the shared exposure.
  const StereoExposure e = AutoExposure(1.5, 0.1, 0.4, 1.0, 0.0, 0.0);
  EXPECT_NEAR(e.left, 3.0, 1e-12);
  EXPECT_NEAR(e.right, 0.75, 1e-12);
  // Half strength: the square roots of those factors.
  const StereoExposure half = AutoExposure(1.0, 0.1, 0.4, 0.5, 0.0, 0.0);
  EXPECT_NEAR(half.left, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(half.right, std::sqrt(0.5), 1e-12);
  // A hunting error of +1 sigma at strength 1 is +0.15 stop: a factor 2^0.15.
  const StereoExposure hunt = AutoExposure(1.0, 0.2, 0.2, 1.0, 1.0, -2.0);
  EXPECT_NEAR(hunt.left, std::pow(2.0, 0.15), 1e-12);
  EXPECT_NEAR(hunt.right, std::pow(2.0, -0.30), 1e-12);
}

TEST(CameraEffectsAutoExposure, TheHuntingErrorIsStandardNormalAndIndependentPerCamera) {
  double sum = 0.0, sum2 = 0.0, cross = 0.0;
  const int n = 20000;
  for (int f = 0; f < n; ++f) {
    const double l = AutoExposureError(1, 3, f, kLeftCamera), r = AutoExposureError(1, 3, f, kRightCamera);
    sum += l;
    sum2 += l * l;
    cross += l * r;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.05);       // 3.5 standard errors
  EXPECT_NEAR(var, 1.0, 0.05);
  EXPECT_NEAR(cross / n, 0.0, 0.05);  // uncorrelated cameras
  EXPECT_NE(AutoExposureError(1, 3, 7, kLeftCamera), AutoExposureError(1, 4, 7, kLeftCamera));
}

TEST(CameraEffectsAutoExposure, MeteringIsTheMeanLuminanceAndWeighsTheCentre) {
  EXPECT_NEAR(MeteredLuminance(Uniform(40, 20, 0.25f)), 0.25, 1e-9);
  // Rec. 709 luminance of pure red: 0.2126.
  Image red(8, 8, 3, 0.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) red.at(0, y, x) = 1.0f;
  EXPECT_NEAR(MeteredLuminance(red), 0.2126, 1e-9);
  // The same bright patch counts more in the centre than in a corner.
  Image centre = Uniform(60, 30, 0.0f), corner = Uniform(60, 30, 0.0f);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x)
      for (int c = 0; c < 3; ++c) {
        centre.at(c, 12 + y, 27 + x) = 1.0f;
        corner.at(c, y, x) = 1.0f;
      }
  EXPECT_GT(MeteredLuminance(centre), 2.0 * MeteredLuminance(corner));
}

TEST(CameraEffectsVignetting, GainIsOneAtTheCentreAndOneMinusTheFalloffAtTheHalfDiagonal) {
  const int W = 1242, H = 375;
  for (int camera : {kLeftCamera, kRightCamera}) {
    const Vignetting v = CameraVignetting(1, camera, 0.3, W, H);
    EXPECT_GE(v.falloff, 0.3 * 0.7 - 1e-12);
    EXPECT_LE(v.falloff, 0.3 * 1.3 + 1e-12);
    EXPECT_LE(std::fabs(v.centre_x - 0.5 * (W - 1)), 0.3 * 0.05 * W + 1e-9);
    EXPECT_LE(std::fabs(v.centre_y - 0.5 * (H - 1)), 0.3 * 0.05 * H + 1e-9);
    EXPECT_NEAR(v.Gain(v.centre_x, v.centre_y, W, H), 1.0, 1e-12);
    const double R = 0.5 * std::hypot(W, H);
    EXPECT_NEAR(v.Gain(v.centre_x + R, v.centre_y, W, H), 1.0 - v.falloff, 1e-12);
    EXPECT_NEAR(v.Gain(v.centre_x, v.centre_y - R, W, H), 1.0 - v.falloff, 1e-12);
    // (1 + k r^2 / R^2)^-2 at r = R / 2, with (1 + k)^-2 = 1 - f.
    const double k = 1.0 / std::sqrt(1.0 - v.falloff) - 1.0;
    EXPECT_NEAR(v.Gain(v.centre_x + 0.5 * R, v.centre_y, W, H), 1.0 / std::pow(1.0 + 0.25 * k, 2), 1e-12);
  }
  const Vignetting l = CameraVignetting(1, kLeftCamera, 0.3, W, H), r = CameraVignetting(1, kRightCamera, 0.3, W, H);
  EXPECT_TRUE(l.falloff != r.falloff && l.centre_x != r.centre_x);
}

TEST(CameraEffectsVignetting, StrengthZeroLeavesTheRadianceUntouched) {
  const Vignetting off = CameraVignetting(1, kLeftCamera, 0.0, 64, 32);
  EXPECT_EQ(off.falloff, 0.0);
  Image radiance = Uniform(64, 32, 0.5f);
  ApplyVignetting(off, &radiance);
  for (float v : radiance.data) ASSERT_EQ(v, 0.5f);
  Image dimmed = Uniform(64, 32, 0.5f);
  const Vignetting on = CameraVignetting(1, kLeftCamera, 0.3, 64, 32);
  ApplyVignetting(on, &dimmed);
  EXPECT_NEAR(dimmed.at(1, 0, 0), 0.5 * on.Gain(0, 0, 64, 32), 1e-6);
  EXPECT_LT(dimmed.at(1, 0, 0), 0.45f);
}

TEST(CameraEffectsResponse, TheToneCurveIsMonotoneFixesItsEndsAndIsTheSmoothstepAtOne) {
  EXPECT_EQ(ApplyResponseCurve(0.0, 0.37), 0.37);
  // Smoothstep at 1/4: (1/16) (3 - 1/2) = 5/32.
  EXPECT_NEAR(ApplyResponseCurve(1.0, 0.25), 5.0 / 32.0, 1e-15);
  for (double s : {-1.0, -0.4, 0.4, 1.0}) {
    EXPECT_NEAR(ApplyResponseCurve(s, 0.0), 0.0, 1e-15);
    EXPECT_NEAR(ApplyResponseCurve(s, 0.5), 0.5, 1e-15);
    EXPECT_NEAR(ApplyResponseCurve(s, 1.0), 1.0, 1e-15);
    for (int i = 1; i <= 1000; ++i)
      ASSERT_GE(ApplyResponseCurve(s, i / 1000.0), ApplyResponseCurve(s, (i - 1) / 1000.0)) << s << " " << i;
  }
  for (std::uint64_t seed = 1; seed < 20; ++seed) {
    const double l = CameraResponseCurve(seed, kLeftCamera, 0.4), r = CameraResponseCurve(seed, kRightCamera, 0.4);
    EXPECT_GE(l, 0.2 - 1e-12);
    EXPECT_LE(l, 0.4 + 1e-12);
    EXPECT_LE(r, -0.2 + 1e-12);
    EXPECT_GE(r, -0.4 - 1e-12);
  }
  EXPECT_EQ(CameraResponseCurve(3, kRightCamera, 0.0), 0.0);
}

TEST(CameraEffectsResponse, FormImageAppliesTheToneCurveAfterTheGammaEncoding) {
  // Radiance 0.03 encodes to y = 0.203, where the S-curve darkens by 0.8 (y - S(y)) = 0.077.
  Image radiance(1, 1, 3, 0.03f);
  SensorNoise none;
  none.shot = none.read = 0.0;
  CameraResponse r;
  r.tone = 0.8;
  const double y = std::pow(0.03f, 1.0 / 2.2);
  const double expected = 255.0 * (y + 0.8 * (y * y * (3.0 - 2.0 * y) - y));
  const cv::Mat image = FormImage(radiance, 1.0, r, none, 1);
  EXPECT_NEAR(image.at<cv::Vec3b>(0, 0)[1], expected, 1.0);  // the table's interpolation
  const cv::Mat plain = FormImage(radiance, 1.0, CameraResponse{}, none, 1);
  EXPECT_GT(plain.at<cv::Vec3b>(0, 0)[1] - image.at<cv::Vec3b>(0, 0)[1], 15);
}

// A car-paint (or brick) box face facing -x, seen by two eyes 0.54 m apart under a sun that
// the face reflects towards the eyes.
struct GlossyFace {
  StreetScene scene;
  std::vector<Primitive> prims;
  ShadingContext ctx;
  RayHit hit;
  Vec3 point{10.0, 0.0, 1.0};

  explicit GlossyFace(Material material, double specular) {
    scene.light.to_sun = Normalized(Vec3{-1.0, 0.05, 0.4});
    scene.light.sun = {1.0, 0.96, 0.88};
    scene.light.ambient = {0.3, 0.32, 0.36};
    scene.light.sky_horizon = {0.78, 0.84, 0.92};
    scene.light.sky_zenith = {0.3, 0.45, 0.8};
    Primitive p;
    p.surface.material = material;
    p.surface.colour = {0.5, 0.1, 0.1};
    prims.push_back(p);
    ctx.scene = &scene;
    ctx.primitives = &prims;
    ctx.first_moving = prims.size();
    ctx.specular = specular;
    hit.primitive = 0;
    hit.surface.normal = {-1.0, 0.0, 0.0};
    hit.surface.t = 10.0;
  }
  Vec3 Seen(const Vec3& eye) const { return SurfaceRadiance(ctx, hit, point, 0.01, Normalized(point - eye)); }
};

double Distance(const Vec3& a, const Vec3& b) { return Norm(a - b); }

TEST(CameraEffectsSpecular, PaintAndGlassDifferBetweenTheViewsOnlyWhenSpecularIsOn) {
  // The sun direction (-1, 0.05, 0.4) mirrored in the face is (-1, -0.05, -0.4): an eye on
  // that ray sees the lobe's peak (h = n).
  const Vec3 eye_a = Vec3{10.0, 0.0, 1.0} + 10.0 * Normalized(Vec3{-1.0, -0.05, -0.4});
  const Vec3 eye_b = eye_a + Vec3{0.0, 0.54, 0.0};
  for (Material m : {Material::kCarPaint, Material::kGlass}) {
    const GlossyFace matte(m, 0.0), glossy(m, 1.0);
    EXPECT_EQ(Distance(matte.Seen(eye_a), matte.Seen(eye_b)), 0.0);
    EXPECT_GT(Distance(glossy.Seen(eye_a), glossy.Seen(eye_b)), 0.05);
    // On the mirror ray the highlight is F0 (m + 8) / 8 x sun over the diffuse part.
    EXPECT_GT(glossy.Seen(eye_a).x - matte.Seen(eye_a).x, 0.04 * (300.0 + 8.0) / 8.0 * 0.9);
  }
  // Brick stays Lambertian: the same from both eyes whatever the strength.
  const GlossyFace brick(Material::kBrick, 1.0);
  EXPECT_EQ(Distance(brick.Seen(eye_a), brick.Seen(eye_b)), 0.0);
}

// Every file of one kind (image_02, image_03 or depth of image_02) of a world, concatenated.
std::string AllFiles(const std::string& root, const std::string& kind, const WorldOptions& o) {
  std::string bytes;
  for (int d = 0; d < o.drives; ++d)
    for (int f = 0; f < o.frames; ++f) {
      char id[16];
      std::snprintf(id, sizeof id, "%010d.png", f);
      bytes += testing::ReadFile(root + "/" + o.date + "/" + DriveName(o, d) + "/" + kind + "/" + id);
    }
  return bytes;
}

// Every effect changes the rendered images of a tiny world and none changes its depth.
TEST(CameraEffectsWorld, EachEffectChangesTheImagesAndNeverTheGeometry) {
  testing::KittiTempDir base_dir;
  WorldOptions base = testing::TinyWorldOptions(base_dir.path());
  base.format = "png";
  GenerateWorld(base, nullptr);
  const std::string left = "image_02/data", right = "image_03/data", depth = "proj_depth/groundtruth/image_02";
  struct Case {
    const char* name;
    void (*set)(CameraEffectsOptions*);
  };
  const Case cases[] = {
      {"auto_exposure", [](CameraEffectsOptions* e) { e->auto_exposure = 1.0; }},
      {"vignetting", [](CameraEffectsOptions* e) { e->vignetting = 0.3; }},
      {"response_difference", [](CameraEffectsOptions* e) { e->response_difference = 0.4; }},
      {"specular", [](CameraEffectsOptions* e) { e->specular = 1.0; }},
  };
  const std::string base_depth = AllFiles(base_dir.path(), depth, base);
  ASSERT_GT(base_depth.size(), 1000u);
  for (const Case& c : cases) {
    testing::KittiTempDir dir;
    WorldOptions o = base;
    o.out = dir.path();
    c.set(&o.effects);
    GenerateWorld(o, nullptr);
    EXPECT_NE(AllFiles(dir.path(), right, o), AllFiles(base_dir.path(), right, base)) << c.name;
    EXPECT_NE(AllFiles(dir.path(), left, o), AllFiles(base_dir.path(), left, base)) << c.name;
    EXPECT_EQ(AllFiles(dir.path(), depth, o), base_depth) << c.name;
  }
}

TEST(CameraEffectsWorld, OutOfRangeStrengthsAreRefusedByName) {
  testing::KittiTempDir dir;
  WorldOptions o = testing::TinyWorldOptions(dir.path());
  auto refuses = [&](void (*set)(CameraEffectsOptions*), const std::string& flag) {
    WorldOptions bad = o;
    set(&bad.effects);
    try {
      GenerateWorld(bad, nullptr);
      ADD_FAILURE() << flag << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(flag), std::string::npos) << e.what();
    }
  };
  refuses([](CameraEffectsOptions* e) { e->auto_exposure = 1.5; }, "--auto_exposure");
  refuses([](CameraEffectsOptions* e) { e->vignetting = -0.1; }, "--vignetting");
  refuses([](CameraEffectsOptions* e) { e->response_difference = NAN; }, "--response_difference");
  refuses([](CameraEffectsOptions* e) { e->specular = 3.0; }, "--specular");
}

}  // namespace
}  // namespace zdepth::world
