#include "src/inference/disparity_post_process.h"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace zdepth {

void PostProcessDisparity(const float* disparity, const float* disparity_of_flipped, int height, int width, float* out) {
  std::vector<double> ramp(width);  // a(x)
  for (int x = 0; x < width; ++x) {
    const double u = width > 1 ? static_cast<double>(x) / (width - 1) : 0.0;
    ramp[x] = 1.0 - std::clamp(20.0 * (u - 0.05), 0.0, 1.0);
  }
  for (int y = 0; y < height; ++y) {
    const float* d = disparity + static_cast<std::size_t>(y) * width;
    const float* f = disparity_of_flipped + static_cast<std::size_t>(y) * width;
    float* o = out + static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      const double a = ramp[x], b = ramp[width - 1 - x];
      const double direct = d[x], mirrored = f[width - 1 - x];
      o[x] = static_cast<float>(b * direct + a * mirrored + (1.0 - a - b) * 0.5 * (direct + mirrored));
    }
  }
}

}  // namespace zdepth
