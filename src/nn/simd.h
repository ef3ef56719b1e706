#ifndef ZDEPTH_SRC_NN_SIMD_H_
#define ZDEPTH_SRC_NN_SIMD_H_

// The one place the vector intrinsics are included, and the thin layer that lets the
// convolution engine (conv_kernels.cpp) be written once for AVX-512 (16 lanes) and AVX2 + FMA
// (8 lanes). A lane mask is stored as an integer bit set (bit l = lane l) on both: AVX-512
// uses it as a k-register, AVX2 expands it through a 256-entry table at the load/store.
//
// GCC 12's avx512fintrin.h builds some intrinsics (_mm512_min_ps, _mm512_scalef_ps, ...) on a
// self-initialised "undefined" vector and then warns -Wmaybe-uninitialized wherever they are
// inlined (GCC bug 105593, fixed in GCC 13); the header's lines are marked as exempt so that
// our own code stays -Wall clean.

#if defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#define ZDEPTH_SIMD_KERNELS 1
#elif defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define ZDEPTH_SIMD_KERNELS 1
#endif

#if defined(ZDEPTH_SIMD_KERNELS)

#include <algorithm>
#include <cstdint>

namespace zdepth::nn::simd {

#if defined(__AVX512F__)
constexpr int kLanes = 16;
using Vec = __m512;
using Mask = std::uint16_t;
constexpr Mask kFullMask = 0xFFFF;
inline Vec Zero() { return _mm512_setzero_ps(); }
inline Vec Set1(float v) { return _mm512_set1_ps(v); }
inline Vec Load(const float* p) { return _mm512_loadu_ps(p); }
inline void Store(float* p, Vec v) { _mm512_storeu_ps(p, v); }
inline Vec LoadMasked(Mask m, const float* p) { return _mm512_maskz_loadu_ps(m, p); }
inline void StoreMasked(float* p, Mask m, Vec v) { _mm512_mask_storeu_ps(p, m, v); }
inline Vec Fma(Vec a, Vec b, Vec c) { return _mm512_fmadd_ps(a, b, c); }
inline Vec Add(Vec a, Vec b) { return _mm512_add_ps(a, b); }
inline float ReduceAdd(Vec v) { return _mm512_reduce_add_ps(v); }
inline Vec Sub(Vec a, Vec b) { return _mm512_sub_ps(a, b); }
inline Vec Mul(Vec a, Vec b) { return _mm512_mul_ps(a, b); }
inline Vec Div(Vec a, Vec b) { return _mm512_div_ps(a, b); }
inline Vec Min(Vec a, Vec b) { return _mm512_min_ps(a, b); }
inline Vec Max(Vec a, Vec b) { return _mm512_max_ps(a, b); }
inline Vec Sqrt(Vec a) { return _mm512_sqrt_ps(a); }
inline Vec Fnma(Vec a, Vec b, Vec c) { return _mm512_fnmadd_ps(a, b, c); }  // c - a b
inline Vec RoundNearest(Vec a) { return _mm512_roundscale_ps(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
// 2^n for integral n in [-127, 127].
inline Vec Exp2Integral(Vec n) { return _mm512_scalef_ps(_mm512_set1_ps(1.0f), n); }
// x > 0 ? a : b, lane by lane.
inline Vec SelectPositive(Vec x, Vec a, Vec b) {
  return _mm512_mask_blend_ps(_mm512_cmp_ps_mask(x, _mm512_setzero_ps(), _CMP_GT_OQ), b, a);
}
#else
constexpr int kLanes = 8;
using Vec = __m256;
using Mask = std::uint8_t;
constexpr Mask kFullMask = 0xFF;

// kMaskLanes[m][l] = -1 if bit l of m is set: the vector form of a bit-set mask.
struct MaskTable {
  alignas(32) std::int32_t lanes[256][8];
  constexpr MaskTable() : lanes() {
    for (int m = 0; m < 256; ++m)
      for (int l = 0; l < 8; ++l) lanes[m][l] = (m >> l) & 1 ? -1 : 0;
  }
};
inline constexpr MaskTable kMaskTable{};
inline __m256i Expand(Mask m) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(kMaskTable.lanes[m])); }

inline Vec Zero() { return _mm256_setzero_ps(); }
inline Vec Set1(float v) { return _mm256_set1_ps(v); }
inline Vec Load(const float* p) { return _mm256_loadu_ps(p); }
inline void Store(float* p, Vec v) { _mm256_storeu_ps(p, v); }
// Masked-off lanes are neither read nor written (no fault past a row's end), as on AVX-512.
inline Vec LoadMasked(Mask m, const float* p) {
  return m == kFullMask ? _mm256_loadu_ps(p) : _mm256_maskload_ps(p, Expand(m));
}
inline void StoreMasked(float* p, Mask m, Vec v) {
  if (m == kFullMask)
    _mm256_storeu_ps(p, v);
  else if (m != 0)
    _mm256_maskstore_ps(p, Expand(m), v);
}
inline Vec Fma(Vec a, Vec b, Vec c) { return _mm256_fmadd_ps(a, b, c); }
inline Vec Add(Vec a, Vec b) { return _mm256_add_ps(a, b); }
inline float ReduceAdd(Vec v) {
  const __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 t = _mm_add_ps(s, _mm_movehl_ps(s, s));
  return _mm_cvtss_f32(_mm_add_ss(t, _mm_shuffle_ps(t, t, 1)));
}
inline Vec Sub(Vec a, Vec b) { return _mm256_sub_ps(a, b); }
inline Vec Mul(Vec a, Vec b) { return _mm256_mul_ps(a, b); }
inline Vec Div(Vec a, Vec b) { return _mm256_div_ps(a, b); }
inline Vec Min(Vec a, Vec b) { return _mm256_min_ps(a, b); }
inline Vec Max(Vec a, Vec b) { return _mm256_max_ps(a, b); }
inline Vec Sqrt(Vec a) { return _mm256_sqrt_ps(a); }
inline Vec Fnma(Vec a, Vec b, Vec c) { return _mm256_fnmadd_ps(a, b, c); }  // c - a b
inline Vec RoundNearest(Vec a) { return _mm256_round_ps(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
// 2^n for integral n in [-126, 127], built in the exponent field (n = -127 gives 0, not
// AVX-512's denormal 2^-127: expm1 of such x is -1 either way).
inline Vec Exp2Integral(Vec n) {
  const __m256i e = _mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127));
  return _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_max_epi32(e, _mm256_setzero_si256()), 23));
}
inline Vec SelectPositive(Vec x, Vec a, Vec b) {
  return _mm256_blendv_ps(b, a, _mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_GT_OQ));
}
#endif

// Lanes l with lo <= l < hi.
inline Mask LaneRange(int lo, int hi) {
  lo = std::max(lo, 0);
  hi = std::min(hi, kLanes);
  if (hi <= lo) return 0;
  return static_cast<Mask>(((1u << hi) - 1u) & ~((1u << lo) - 1u));
}

// A loaded vector pinned to a register: without it GCC folds the load into each FMA that
// uses it, multiplying the loads of a dot-product loop.
inline Vec InRegister(Vec v) {
  asm("" : "+v"(v));
  return v;
}

}  // namespace zdepth::nn::simd

#endif  // ZDEPTH_SIMD_KERNELS

#endif  // ZDEPTH_SRC_NN_SIMD_H_
