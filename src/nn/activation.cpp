#include "src/nn/activation.h"

#include <cmath>

#include "src/nn/backward_fault.h"
#include "src/nn/vector_math.h"

namespace zdepth::nn {

template <typename T>
void EluForward(const T* x, T* y, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) y[i] = x[i] > T(0) ? x[i] : std::expm1(x[i]);
}
template <typename T>
void EluBackward(const T* y, const T* dy, T* dx, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dx[i] = y[i] > T(0) ? dy[i] : dy[i] * (y[i] + T(1));
  ApplyBackwardFault(BackwardFault::kElu, dx, n);
}
template <typename T>
void SigmoidForward(const T* x, T* y, std::size_t n, T scale) {
  for (std::size_t i = 0; i < n; ++i) y[i] = scale / (T(1) + std::exp(-x[i]));
}
template <typename T>
void SigmoidBackward(const T* y, const T* dy, T* dx, std::size_t n, T scale) {
  for (std::size_t i = 0; i < n; ++i) dx[i] = dy[i] * y[i] * (T(1) - y[i] / scale);
  ApplyBackwardFault(BackwardFault::kSigmoid, dx, n);
}

#if defined(ZDEPTH_SIMD_KERNELS)
// Float versions: a vector at a time (simd.h), the tail through a mask.
namespace {
using simd::kLanes;
using simd::Vec;
inline simd::Mask TailMask(std::size_t remaining) {
  return remaining >= static_cast<std::size_t>(kLanes) ? simd::kFullMask
                                                       : simd::LaneRange(0, static_cast<int>(remaining));
}
}  // namespace

template <>
void EluForward<float>(const float* x, float* y, std::size_t n) {
  const Vec zero = simd::Zero();
  for (std::size_t i = 0; i < n; i += kLanes) {
    const simd::Mask m = TailMask(n - i);
    const Vec v = simd::LoadMasked(m, x + i);
    simd::StoreMasked(y + i, m, simd::SelectPositive(v, v, Expm1(simd::Min(v, zero))));
  }
}
template <>
void EluBackward<float>(const float* y, const float* dy, float* dx, std::size_t n) {
  const Vec one = simd::Set1(1.0f);
  for (std::size_t i = 0; i < n; i += kLanes) {
    const simd::Mask m = TailMask(n - i);
    const Vec v = simd::LoadMasked(m, y + i), g = simd::LoadMasked(m, dy + i);
    const Vec slope = simd::SelectPositive(v, one, simd::Add(v, one));
    simd::StoreMasked(dx + i, m, simd::Mul(g, slope));
  }
}
template <>
void SigmoidForward<float>(const float* x, float* y, std::size_t n, float scale) {
  const Vec two = simd::Set1(2.0f), s = simd::Set1(scale);
  for (std::size_t i = 0; i < n; i += kLanes) {
    const simd::Mask m = TailMask(n - i);
    const Vec v = simd::LoadMasked(m, x + i);
    // 1 + e^-x = 2 + expm1(-x)
    const Vec denom = simd::Add(two, Expm1(simd::Sub(simd::Zero(), v)));
    simd::StoreMasked(y + i, m, simd::Div(s, denom));
  }
}
template <>
void SigmoidBackward<float>(const float* y, const float* dy, float* dx, std::size_t n, float scale) {
  const Vec one = simd::Set1(1.0f), inv = simd::Set1(1.0f / scale);
  for (std::size_t i = 0; i < n; i += kLanes) {
    const simd::Mask m = TailMask(n - i);
    const Vec v = simd::LoadMasked(m, y + i), g = simd::LoadMasked(m, dy + i);
    const Vec slope = simd::Mul(v, simd::Fnma(v, inv, one));
    simd::StoreMasked(dx + i, m, simd::Mul(g, slope));
  }
}
#endif  // ZDEPTH_SIMD_KERNELS

template <typename T>
void ScaleForward(const T* x, T* y, std::size_t n, T scale) {
  for (std::size_t i = 0; i < n; ++i) y[i] = scale * x[i];
}
template <typename T>
void ScaleBackward(const T* dy, T* dx, std::size_t n, T scale) {
  for (std::size_t i = 0; i < n; ++i) dx[i] = scale * dy[i];
}

template <typename T>
void ActivationForward(Activation act, const T* x, T* y, std::size_t n, T scale) {
  switch (act) {
    case Activation::kIdentity:
      if (x != y)
        for (std::size_t i = 0; i < n; ++i) y[i] = x[i];
      return;
    case Activation::kElu:
      EluForward(x, y, n);
      return;
    case Activation::kSigmoid:
      SigmoidForward(x, y, n, scale);
      return;
  }
}
template <typename T>
void ActivationBackward(Activation act, const T* y, const T* dy, T* dx, std::size_t n, T scale) {
  switch (act) {
    case Activation::kIdentity:
      if (dx != dy)
        for (std::size_t i = 0; i < n; ++i) dx[i] = dy[i];
      return;
    case Activation::kElu:
      EluBackward(y, dy, dx, n);
      return;
    case Activation::kSigmoid:
      SigmoidBackward(y, dy, dx, n, scale);
      return;
  }
}

#define ZDEPTH_INSTANTIATE(T)                                                             \
  template void EluForward<T>(const T*, T*, std::size_t);                                 \
  template void EluBackward<T>(const T*, const T*, T*, std::size_t);                      \
  template void SigmoidForward<T>(const T*, T*, std::size_t, T);                          \
  template void SigmoidBackward<T>(const T*, const T*, T*, std::size_t, T);               \
  template void ScaleForward<T>(const T*, T*, std::size_t, T);                            \
  template void ScaleBackward<T>(const T*, T*, std::size_t, T);                           \
  template void ActivationForward<T>(Activation, const T*, T*, std::size_t, T);           \
  template void ActivationBackward<T>(Activation, const T*, const T*, T*, std::size_t, T);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth::nn
