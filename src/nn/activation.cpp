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

#if defined(__AVX512F__)
// Float versions: 16 lanes at a time, the tail through a mask.
namespace {
inline __mmask16 TailMask(std::size_t remaining) {
  return remaining >= 16 ? __mmask16(0xFFFF) : static_cast<__mmask16>((1u << remaining) - 1u);
}
}  // namespace

template <>
void EluForward<float>(const float* x, float* y, std::size_t n) {
  const __m512 zero = _mm512_setzero_ps();
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    const __m512 v = _mm512_maskz_loadu_ps(m, x + i);
    const __m512 neg = Expm1(_mm512_min_ps(v, zero));
    _mm512_mask_storeu_ps(y + i, m, _mm512_mask_blend_ps(_mm512_cmp_ps_mask(v, zero, _CMP_GT_OQ), neg, v));
  }
}
template <>
void EluBackward<float>(const float* y, const float* dy, float* dx, std::size_t n) {
  const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f);
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    const __m512 v = _mm512_maskz_loadu_ps(m, y + i), g = _mm512_maskz_loadu_ps(m, dy + i);
    const __m512 slope = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(v, zero, _CMP_GT_OQ), _mm512_add_ps(v, one), one);
    _mm512_mask_storeu_ps(dx + i, m, _mm512_mul_ps(g, slope));
  }
}
template <>
void SigmoidForward<float>(const float* x, float* y, std::size_t n, float scale) {
  const __m512 two = _mm512_set1_ps(2.0f), s = _mm512_set1_ps(scale);
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    const __m512 v = _mm512_maskz_loadu_ps(m, x + i);
    // 1 + e^-x = 2 + expm1(-x)
    const __m512 denom = _mm512_add_ps(two, Expm1(_mm512_sub_ps(_mm512_setzero_ps(), v)));
    _mm512_mask_storeu_ps(y + i, m, _mm512_div_ps(s, denom));
  }
}
template <>
void SigmoidBackward<float>(const float* y, const float* dy, float* dx, std::size_t n, float scale) {
  const __m512 one = _mm512_set1_ps(1.0f), inv = _mm512_set1_ps(1.0f / scale);
  for (std::size_t i = 0; i < n; i += 16) {
    const __mmask16 m = TailMask(n - i);
    const __m512 v = _mm512_maskz_loadu_ps(m, y + i), g = _mm512_maskz_loadu_ps(m, dy + i);
    const __m512 slope = _mm512_mul_ps(v, _mm512_fnmadd_ps(v, inv, one));
    _mm512_mask_storeu_ps(dx + i, m, _mm512_mul_ps(g, slope));
  }
}
#endif  // __AVX512F__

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
