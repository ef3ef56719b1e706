#include "src/world/camera_effects.h"

#include <cmath>
#include <vector>

#include "src/world/hash_noise.h"

namespace zdepth {
namespace world {
namespace {

constexpr double kMeteringSigma = 0.35;   // of each image side
constexpr double kHuntingStops = 0.15;    // exposure loop error, 1 sigma at strength 1
constexpr double kFalloffSpread = 0.3;    // per-camera fall-off: strength * (1 +- 0.3)
constexpr double kCentreSpread = 0.05;    // per-camera optical centre: +- 5 % of each side

// Streams of the per-camera draws (distinct from every other stream of the world).
constexpr std::uint64_t kExposureStream = 0xAE01ull;
constexpr std::uint64_t kVignettingStream = 0x71C3ull;
constexpr std::uint64_t kResponseStream = 0x5C2Full;

double SignedUnit(std::uint64_t h) { return 2.0 * ToUnit(h) - 1.0; }

}  // namespace

double MeteredLuminance(const Image& radiance) {
  const int W = radiance.width, H = radiance.height;
  const double sx = kMeteringSigma * W, sy = kMeteringSigma * H;
  const double cx = 0.5 * (W - 1), cy = 0.5 * (H - 1);
  std::vector<double> wx(W);
  for (int x = 0; x < W; ++x) wx[x] = std::exp(-0.5 * (x - cx) * (x - cx) / (sx * sx));
  double sum = 0.0, weights = 0.0;
  for (int y = 0; y < H; ++y) {
    const double wy = std::exp(-0.5 * (y - cy) * (y - cy) / (sy * sy));
    const float* r = radiance.row(0, y);
    const float* g = radiance.row(radiance.channels > 1 ? 1 : 0, y);
    const float* b = radiance.row(radiance.channels > 2 ? 2 : 0, y);
    for (int x = 0; x < W; ++x) {
      const double w = wx[x] * wy;
      sum += w * (0.2126 * r[x] + 0.7152 * g[x] + 0.0722 * b[x]);
      weights += w;
    }
  }
  return sum / weights;
}

double AutoExposureError(std::uint64_t seed, int drive, int frame, int camera) {
  return ToGaussian(Hash(Hash(seed, kExposureStream, static_cast<std::uint64_t>(drive)),
                         static_cast<std::uint64_t>(frame), static_cast<std::uint64_t>(camera)));
}

StereoExposure AutoExposure(double shared, double metered_left, double metered_right, double strength,
                            double error_left, double error_right) {
  if (strength == 0.0) return {shared, shared};
  // A black frame meters nothing: the loop keeps the shared exposure.
  const double floor = 1e-6;
  const double ml = std::fmax(metered_left, floor), mr = std::fmax(metered_right, floor);
  const double pair = std::sqrt(ml * mr);
  StereoExposure e;
  e.left = shared * std::pow(pair / ml, strength) * std::exp2(strength * kHuntingStops * error_left);
  e.right = shared * std::pow(pair / mr, strength) * std::exp2(strength * kHuntingStops * error_right);
  return e;
}

double Vignetting::Gain(double x, double y, int width, int height) const {
  if (falloff == 0.0) return 1.0;
  const double r2 = (x - centre_x) * (x - centre_x) + (y - centre_y) * (y - centre_y);
  const double R2 = 0.25 * (static_cast<double>(width) * width + static_cast<double>(height) * height);
  const double k = 1.0 / std::sqrt(1.0 - falloff) - 1.0;
  const double q = 1.0 + k * r2 / R2;
  return 1.0 / (q * q);
}

Vignetting CameraVignetting(std::uint64_t seed, int camera, double strength, int width, int height) {
  Vignetting v;
  const std::uint64_t s = Hash(seed, kVignettingStream, static_cast<std::uint64_t>(camera));
  v.falloff = strength * (1.0 + kFalloffSpread * SignedUnit(Hash(s, 0)));
  v.centre_x = 0.5 * (width - 1) + strength * kCentreSpread * width * SignedUnit(Hash(s, 1));
  v.centre_y = 0.5 * (height - 1) + strength * kCentreSpread * height * SignedUnit(Hash(s, 2));
  return v;
}

void ApplyVignetting(const Vignetting& v, Image* radiance) {
  if (v.falloff == 0.0) return;
  const int W = radiance->width, H = radiance->height;
#pragma omp parallel for schedule(static)
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const float g = static_cast<float>(v.Gain(x, y, W, H));
      for (int c = 0; c < radiance->channels; ++c) radiance->row(c, y)[x] *= g;
    }
  }
}

double CameraResponseCurve(std::uint64_t seed, int camera, double strength) {
  const double magnitude = strength * (0.75 + 0.25 * SignedUnit(Hash(seed, kResponseStream, static_cast<std::uint64_t>(camera))));
  return camera == kLeftCamera ? magnitude : -magnitude;
}

}  // namespace world
}  // namespace zdepth
