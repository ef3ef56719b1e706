#include "src/nn/adam.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "src/nn/simd.h"

namespace zdepth::nn {

template <typename T>
Adam<T>::Adam(std::size_t parameter_count, Schedule schedule, AdamOptions options)
    : schedule_(std::move(schedule)), options_(options), m_(parameter_count), v_(parameter_count) {
  if (!schedule_) throw std::invalid_argument("Adam: a learning-rate schedule is required");
  m_.Fill(T(0));
  v_.Fill(T(0));
}

template <typename T>
double Adam<T>::Step(ParameterSet<T>* params) {
  if (params->size() != m_.size())
    throw std::invalid_argument("Adam: built for " + std::to_string(m_.size()) + " parameters, got " +
                                std::to_string(params->size()));
  ++step_;
  const double lr = schedule_(step_);
  const double b1 = options_.beta1, b2 = options_.beta2;
  // Bias corrections folded into the step size and epsilon (same update, fewer operations):
  //   theta -= lr sqrt(1 - b2^t) / (1 - b1^t) * m / (sqrt(v) + eps sqrt(1 - b2^t))
  const double c1 = 1.0 - std::pow(b1, static_cast<double>(step_));
  const double c2 = std::sqrt(1.0 - std::pow(b2, static_cast<double>(step_)));
  const T alpha = static_cast<T>(lr * c2 / c1), eps = static_cast<T>(options_.epsilon * c2);
  const T tb1 = static_cast<T>(b1), tb2 = static_cast<T>(b2), one = T(1);
  T* theta = params->values();
  const T* g = params->gradients();
  T* m = m_.data();
  T* v = v_.data();
  const std::int64_t n = static_cast<std::int64_t>(m_.size());
  std::int64_t vectorized = 0;
#if defined(ZDEPTH_SIMD_KERNELS)
  // GCC does not vectorise std::sqrt (errno), and Adam streams 4 arrays of ~38 M floats.
  if constexpr (std::is_same_v<T, float>) {
    using simd::Vec;
    constexpr int L = simd::kLanes;
    vectorized = n / L * L;
    const Vec vb1 = simd::Set1(tb1), vb2 = simd::Set1(tb2), va = simd::Set1(alpha);
    const Vec vc1 = simd::Set1(one - tb1), vc2 = simd::Set1(one - tb2), veps = simd::Set1(eps);
#pragma omp parallel for schedule(static) if (n > 65536)
    for (std::int64_t i = 0; i < vectorized; i += L) {
      const Vec gi = simd::Load(g + i);
      const Vec mi = simd::Fma(vb1, simd::Load(m + i), simd::Mul(vc1, gi));
      const Vec vi = simd::Fma(vb2, simd::Load(v + i), simd::Mul(vc2, simd::Mul(gi, gi)));
      simd::Store(m + i, mi);
      simd::Store(v + i, vi);
      const Vec step = simd::Div(simd::Mul(va, mi), simd::Add(simd::Sqrt(vi), veps));
      simd::Store(theta + i, simd::Sub(simd::Load(theta + i), step));
    }
  }
#endif
  for (std::int64_t i = vectorized; i < n; ++i) {
    m[i] = tb1 * m[i] + (one - tb1) * g[i];
    v[i] = tb2 * v[i] + (one - tb2) * g[i] * g[i];
    theta[i] -= alpha * m[i] / (std::sqrt(v[i]) + eps);
  }
  return lr;
}

template class Adam<float>;
template class Adam<double>;

}  // namespace zdepth::nn
