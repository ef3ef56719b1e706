#ifndef ZDEPTH_SRC_WORLD_CAMERA_EFFECTS_H_
#define ZDEPTH_SRC_WORLD_CAMERA_EFFECTS_H_

// The differences between the two cameras of a real rig that are local or change frame by
// frame (issue 25). The per-drive gain / bias / gamma of photometric_camera.h is global, and
// a network can absorb it; the paper's argument for ZNCC is these. Each effect has a
// strength, 0 (off) by default, so the default world is the one of issue 10; the study's
// real-camera world turns them all on (experiments/study/full.conf).
//
//   auto-exposure  each camera meters its own frame: the centre-weighted mean linear
//                  luminance M_c (Gaussian weight, sigma = 0.35 of each side) through its own
//                  lens, and an exposure loop that has not settled. With a = strength,
//                  e_c = e * (sqrt(M_2 M_3) / M_c)^a * 2^(a * 0.15 * g_c),
//                  e the drive's shared exposure of the frame, g_c ~ N(0, 1) per camera and
//                  frame: a pulls each camera towards its own metering (a = 1: fully), keeps
//                  the pair's geometric mean, and adds +-0.15 stop (1 sigma) of hunting.
//   vignetting     radial fall-off of the lens, per camera (fixed across drives):
//                  g(r) = (1 + k r^2 / R^2)^-2, k = (1 - f)^-1/2 - 1, so that g = 1 at the
//                  camera's optical centre and 1 - f at the distance R of the image's half
//                  diagonal; f = strength * (1 + 0.3 u), the centre at the image centre
//                  + strength * (0.05 W u', 0.05 H u''), u, u', u'' uniform in [-1, 1].
//   response       the camera's tone curve after its gamma encoding y, per camera (fixed
//                  across drives): y' = y + s (y^2 (3 - 2 y) - y), an S-curve for s > 0 and
//                  its inverse for s < 0, monotone for |s| <= 1, y' = y at 0, 1/2 and 1.
//                  The left camera's s = strength (0.75 + 0.25 u), the right one's
//                  -strength (0.75 + 0.25 u'), so that the pair always differs by >= strength.
//   specular       view-dependent highlights on car paint and glass: on the scene side,
//                  ShadingContext::specular (shading.h).

#include <cstdint>

#include "src/image/image.h"

namespace zdepth {
namespace world {

struct CameraEffectsOptions {
  double auto_exposure = 0.0;        // a in [0, 1]
  double vignetting = 0.0;           // in [0, 0.6]: corner fall-off ~ strength
  double response_difference = 0.0;  // in [0, 1]: |s| <= strength
  double specular = 0.0;             // in [0, 2]: the scene's paint and glass (shading.h)
};

// KITTI's camera numbers of the colour pair.
constexpr int kLeftCamera = 2;
constexpr int kRightCamera = 3;

// --- auto-exposure ---------------------------------------------------------------------

// Centre-weighted mean linear luminance (0.2126 R + 0.7152 G + 0.0722 B) of a radiance image.
double MeteredLuminance(const Image& radiance);

// The exposure loop's error g_c ~ N(0, 1) of a camera at a frame of a drive.
double AutoExposureError(std::uint64_t seed, int drive, int frame, int camera);

struct StereoExposure {
  double left = 1.0, right = 1.0;
};

// e_2, e_3 of the formula above from the shared exposure, each camera's metering and error.
StereoExposure AutoExposure(double shared, double metered_left, double metered_right, double strength,
                            double error_left, double error_right);

// --- vignetting ------------------------------------------------------------------------

struct Vignetting {
  double falloff = 0.0;           // f: 1 - gain at distance R from the centre
  double centre_x = 0.0, centre_y = 0.0;  // pixels (index coordinates)
  double Gain(double x, double y, int width, int height) const;
};

Vignetting CameraVignetting(std::uint64_t seed, int camera, double strength, int width, int height);

// radiance *= gain, per pixel and channel (a no-op for falloff 0).
void ApplyVignetting(const Vignetting& vignetting, Image* radiance);

// --- response curve ----------------------------------------------------------------------

// s of the formula above for camera kLeftCamera or kRightCamera.
double CameraResponseCurve(std::uint64_t seed, int camera, double strength);

// y' for an encoded value y in [0, 1].
inline double ApplyResponseCurve(double s, double y) { return y + s * (y * y * (3.0 - 2.0 * y) - y); }

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_CAMERA_EFFECTS_H_
