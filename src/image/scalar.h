#ifndef ZDEPTH_SRC_IMAGE_SCALAR_H_
#define ZDEPTH_SRC_IMAGE_SCALAR_H_

// The scalar part of a value that may be a plain number or a ceres::Jet, so that the
// templated math (sampler, patch statistics) can take integer decisions (which pixel to
// read) from the value while the derivative flows through the arithmetic.

#include <ceres/jet.h>

namespace zdepth {

inline double ScalarValue(double v) { return v; }
inline double ScalarValue(float v) { return v; }
template <typename T, int N>
double ScalarValue(const ceres::Jet<T, N>& v) {
  return ScalarValue(v.a);
}

// sign(v) with sign(0) = 0: the derivative of |v| the analytic backward passes use
// (|v| is not differentiable at 0; Jet's abs takes the sign bit there instead).
inline double SignOf(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_SCALAR_H_
