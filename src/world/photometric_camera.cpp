#include "src/world/photometric_camera.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "src/world/camera_effects.h"
#include "src/world/hash_noise.h"

namespace zdepth {
namespace world {

CameraResponse RightCameraResponse(std::uint64_t seed, int drive, double strength) {
  const std::uint64_t s = Hash(seed, 0xCA3ull, static_cast<std::uint64_t>(drive));
  auto draw = [s](int k) { return 2.0 * ToUnit(Hash(s, static_cast<std::uint64_t>(k))) - 1.0; };
  CameraResponse r;
  r.gain = 1.0 + 0.06 * strength * draw(0);
  r.bias = 0.01 * strength * draw(1);
  r.gamma = 1.0 + 0.05 * strength * draw(2);
  return r;
}

cv::Mat FormImage(const Image& radiance, double exposure, const CameraResponse& response,
                  const SensorNoise& noise, std::uint64_t noise_seed) {
  const int W = radiance.width, H = radiance.height;
  cv::Mat out(H, W, CV_8UC3);
  const double exponent = 1.0 / (2.2 * response.gamma);
  // The encoding curve v^exponent as a table over s = sqrt(v), where it is s^(2 exponent),
  // nearly linear, interpolated linearly (pow per sample was the generator's largest cost).
  constexpr int kKnots = 4096;
  std::vector<double> curve(kKnots + 2);
  for (int i = 0; i <= kKnots + 1; ++i) {
    curve[i] = ApplyResponseCurve(response.tone, std::min(1.0, std::pow(static_cast<double>(i) / kKnots, 2.0 * exponent)));
  }
  const bool noisy = noise.shot > 0.0 || noise.read > 0.0;
#pragma omp parallel for schedule(static)
  for (int y = 0; y < H; ++y) {
    unsigned char* row = out.ptr<unsigned char>(y);
    for (int x = 0; x < W; ++x) {
      for (int c = 0; c < 3; ++c) {
        double v = exposure * radiance.at(c, y, x);
        if (noisy) {
          const double sigma = std::sqrt(noise.shot * std::max(0.0, v) + noise.read * noise.read);
          v += sigma * ToApproxGaussian(Hash(noise_seed, static_cast<std::uint64_t>(y),
                                             static_cast<std::uint64_t>(x) * 3 + c));
        }
        v = std::max(0.0, response.gain * v + response.bias);
        const double t = std::sqrt(std::min(1.0, v)) * kKnots;
        const int i = static_cast<int>(t);
        const double encoded = curve[i] + (t - i) * (curve[i + 1] - curve[i]);
        row[3 * x + (2 - c)] = static_cast<unsigned char>(std::lround(255.0 * encoded));
      }
    }
  }
  return out;
}

}  // namespace world
}  // namespace zdepth
