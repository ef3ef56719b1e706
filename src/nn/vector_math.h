#ifndef ZDEPTH_SRC_NN_VECTOR_MATH_H_
#define ZDEPTH_SRC_NN_VECTOR_MATH_H_

// Vector expm1 (AVX-512 or AVX2, simd.h) for the activations (ELU, sigmoid) of the float
// trainer; the double instantiation (gradient checks) uses std::expm1. Range reduction
// x = n ln2 + r, |r| <= ln2 / 2, a degree-7 Taylor polynomial for expm1(r) (truncation
// < 2e-9 relative), then expm1(x) = 2^n expm1(r) + (2^n - 1); for n = 0 this is the
// polynomial itself, so expm1 stays accurate near 0 where e^x - 1 would cancel.

#include "src/nn/simd.h"

#if defined(ZDEPTH_SIMD_KERNELS)

namespace zdepth::nn {

inline simd::Vec Expm1(simd::Vec x) {
  using namespace simd;
  x = Min(Max(x, Set1(-88.0f)), Set1(88.0f));
  const Vec n = RoundNearest(Mul(x, Set1(1.44269504088896341f)));
  // ln2 split in a part exact in float and the remainder (Cody-Waite).
  Vec r = Fnma(n, Set1(0.693359375f), x);
  r = Fnma(n, Set1(-2.12194440e-4f), r);
  Vec p = Set1(1.0f / 5040.0f);
  p = Fma(p, r, Set1(1.0f / 720.0f));
  p = Fma(p, r, Set1(1.0f / 120.0f));
  p = Fma(p, r, Set1(1.0f / 24.0f));
  p = Fma(p, r, Set1(1.0f / 6.0f));
  p = Fma(p, r, Set1(0.5f));
  p = Mul(Mul(p, r), r);
  p = Add(p, r);  // expm1(r)
  const Vec two_n = Exp2Integral(n);
  return Fma(two_n, p, Sub(two_n, Set1(1.0f)));
}

}  // namespace zdepth::nn

#endif  // ZDEPTH_SIMD_KERNELS

#endif  // ZDEPTH_SRC_NN_VECTOR_MATH_H_
