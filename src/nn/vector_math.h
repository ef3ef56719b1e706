#ifndef ZDEPTH_SRC_NN_VECTOR_MATH_H_
#define ZDEPTH_SRC_NN_VECTOR_MATH_H_

// AVX-512 expm1 for the activations (ELU, sigmoid) of the float trainer; the double
// instantiation (gradient checks) uses std::expm1. Range reduction x = n ln2 + r,
// |r| <= ln2 / 2, a degree-7 Taylor polynomial for expm1(r) (truncation < 2e-9 relative),
// then expm1(x) = 2^n expm1(r) + (2^n - 1); for n = 0 this is the polynomial itself, so
// expm1 stays accurate near 0 where e^x - 1 would cancel.

#if defined(__AVX512F__)
#include "src/nn/simd.h"

namespace zdepth::nn {

inline __m512 Expm1(__m512 x) {
  const __m512 lo = _mm512_set1_ps(-88.0f), hi = _mm512_set1_ps(88.0f);
  x = _mm512_min_ps(_mm512_max_ps(x, lo), hi);
  const __m512 n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  // ln2 split in a part exact in float and the remainder (Cody-Waite).
  __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(0.693359375f), x);
  r = _mm512_fnmadd_ps(n, _mm512_set1_ps(-2.12194440e-4f), r);
  __m512 p = _mm512_set1_ps(1.0f / 5040.0f);
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 720.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 120.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 24.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 6.0f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(0.5f));
  p = _mm512_mul_ps(_mm512_mul_ps(p, r), r);
  p = _mm512_add_ps(p, r);  // expm1(r)
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512 two_n = _mm512_scalef_ps(one, n);
  return _mm512_fmadd_ps(two_n, p, _mm512_sub_ps(two_n, one));
}

}  // namespace zdepth::nn

#endif  // __AVX512F__

#endif  // ZDEPTH_SRC_NN_VECTOR_MATH_H_
