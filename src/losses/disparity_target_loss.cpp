#include "src/losses/disparity_target_loss.h"

#include <cmath>

namespace zdepth {

double DisparityTargetL1(const float* d, const float* target, std::size_t n, double weight, float* grad,
                         double scale) {
  std::size_t known = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(target[i] > 0.0f)) continue;
    ++known;
    sum += std::abs(static_cast<double>(d[i]) - target[i]);
  }
  if (known == 0) return 0.0;
  if (grad != nullptr) {
    const double g = scale * weight / static_cast<double>(known);
    for (std::size_t i = 0; i < n; ++i) {
      if (!(target[i] > 0.0f) || d[i] == target[i]) continue;
      grad[i] += static_cast<float>(d[i] > target[i] ? g : -g);
    }
  }
  return weight * sum / static_cast<double>(known);
}

}  // namespace zdepth
