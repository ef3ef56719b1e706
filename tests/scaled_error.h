#ifndef ZDEPTH_TESTS_SCALED_ERROR_H_
#define ZDEPTH_TESTS_SCALED_ERROR_H_

// Float kernels against double references: the float kernels sum hundreds of products, so the
// error is judged against the array's scale.

#include <algorithm>
#include <cmath>
#include <vector>

namespace zdepth::nn {

inline std::vector<float> ToFloat(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

// max |a - b| / (max |b| over the array).
inline double ScaledError(const std::vector<float>& a, const std::vector<double>& b) {
  double scale = 1e-30, err = 0.0;
  for (double v : b) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < a.size(); ++i) err = std::max(err, std::abs(a[i] - b[i]));
  return err / scale;
}

}  // namespace zdepth::nn

#endif  // ZDEPTH_TESTS_SCALED_ERROR_H_
