#ifndef ZDEPTH_SRC_WORLD_PHOTOMETRIC_CAMERA_H_
#define ZDEPTH_SRC_WORLD_PHOTOMETRIC_CAMERA_H_

// Image formation from linear radiance to 8-bit pixels: exposure, the camera's own
// response (gain, bias, gamma), shot and read noise, quantisation. The right camera gets a
// per-drive gain / bias / gamma different from the left one, as real rigs have; that is the
// photometric difference ZNCC is claimed to be robust to (and L1 is not).

#include <cstdint>

#include <opencv2/core.hpp>

#include "src/image/image.h"

namespace zdepth {
namespace world {

struct CameraResponse {
  double gain = 1.0;   // multiplies the exposed radiance
  double bias = 0.0;   // added after the gain (linear units)
  double gamma = 1.0;  // multiplies the encoding exponent 1 / 2.2
  double tone = 0.0;   // s of the tone curve after the encoding (camera_effects.h, response)
};

struct SensorNoise {
  double shot = 2e-4;   // variance per unit of linear signal
  double read = 0.002;  // standard deviation (linear units)
};

// The right camera's response for a drive: gain 1 + 0.06 j a, bias 0.01 j b, gamma
// 1 + 0.05 j c with a, b, c uniform in [-1, 1] from (seed, drive); j = strength
// (--right_photometric_jitter: 1 = mild default, 0 = identical to the left camera).
CameraResponse RightCameraResponse(std::uint64_t seed, int drive, double strength);

// 8-bit BGR image (cv::imwrite order) of exposure * radiance through the response, with
// noise drawn per pixel and channel from noise_seed (independent of the thread count):
// 255 ApplyResponseCurve(tone, max(0, gain (v + noise) + bias)^(1 / (2.2 gamma))), rounded.
cv::Mat FormImage(const Image& radiance, double exposure, const CameraResponse& response,
                  const SensorNoise& noise, std::uint64_t noise_seed);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_PHOTOMETRIC_CAMERA_H_
