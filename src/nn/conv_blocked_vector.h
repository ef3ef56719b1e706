#ifndef ZDEPTH_SRC_NN_CONV_BLOCKED_VECTOR_H_
#define ZDEPTH_SRC_NN_CONV_BLOCKED_VECTOR_H_

// The vector of the channel-blocked convolution (conv_blocked_layout.h): one block of
// ZDEPTH_BLOCK_LANES channels. The blocked sources are compiled twice (CMakeLists.txt):
//   ZDEPTH_BLOCK_LANES = 8 (the default): __m256, AVX2 + FMA builds, namespaces
//     zdepth::nn::blocked (internals) and zdepth::nn::lanes8 (the passes of conv_blocked.h);
//   ZDEPTH_BLOCK_LANES = 16: __m512, AVX-512F builds (issue 28: CPUs whose 512-bit FMA is
//     not split, Zen 5 and Intel, reach twice the 8-lane peak), namespaces blocked16 and
//     lanes16.
// ZDEPTH_BLOCKED_BUILT is 1 where the build has the instructions, else the passes are stubs.
// The kernels use only what both widths have: aligned loads and stores, add, sub, mul, FMA,
// broadcasts and a vector built from its lanes.

#ifndef ZDEPTH_BLOCK_LANES
#define ZDEPTH_BLOCK_LANES 8
#endif

#if ZDEPTH_BLOCK_LANES == 16
#define ZDEPTH_BLOCKED_NS blocked16
#define ZDEPTH_BLOCKED_API_NS lanes16
#if defined(__AVX512F__) && defined(__AVX2__) && defined(__FMA__)
#define ZDEPTH_BLOCKED_BUILT 1
#else
#define ZDEPTH_BLOCKED_BUILT 0
#endif
#elif ZDEPTH_BLOCK_LANES == 8
#define ZDEPTH_BLOCKED_NS blocked
#define ZDEPTH_BLOCKED_API_NS lanes8
#if defined(__AVX2__) && defined(__FMA__)
#define ZDEPTH_BLOCKED_BUILT 1
#else
#define ZDEPTH_BLOCKED_BUILT 0
#endif
#else
#error "ZDEPTH_BLOCK_LANES must be 8 or 16"
#endif

#if ZDEPTH_BLOCKED_BUILT
#include <immintrin.h>

namespace zdepth::nn::ZDEPTH_BLOCKED_NS {

#if ZDEPTH_BLOCK_LANES == 16
using BVec = __m512;
inline BVec VLoad(const float* p) { return _mm512_load_ps(p); }
inline void VStore(float* p, BVec v) { _mm512_store_ps(p, v); }
inline BVec VAdd(BVec a, BVec b) { return _mm512_add_ps(a, b); }
inline BVec VSub(BVec a, BVec b) { return _mm512_sub_ps(a, b); }
inline BVec VMul(BVec a, BVec b) { return _mm512_mul_ps(a, b); }
inline BVec VFmadd(BVec a, BVec b, BVec c) { return _mm512_fmadd_ps(a, b, c); }  // a b + c
inline BVec VSet1(float v) { return _mm512_set1_ps(v); }
inline BVec VBroadcast(const float* p) { return _mm512_set1_ps(*p); }
inline BVec VZero() { return _mm512_setzero_ps(); }
// lane(0), ..., lane(15) in lanes 0 to 15.
template <typename F>
inline BVec VFromLanes(const F& lane) {
  return _mm512_setr_ps(lane(0), lane(1), lane(2), lane(3), lane(4), lane(5), lane(6), lane(7), lane(8), lane(9),
                        lane(10), lane(11), lane(12), lane(13), lane(14), lane(15));
}
#else
using BVec = __m256;
inline BVec VLoad(const float* p) { return _mm256_load_ps(p); }
inline void VStore(float* p, BVec v) { _mm256_store_ps(p, v); }
inline BVec VAdd(BVec a, BVec b) { return _mm256_add_ps(a, b); }
inline BVec VSub(BVec a, BVec b) { return _mm256_sub_ps(a, b); }
inline BVec VMul(BVec a, BVec b) { return _mm256_mul_ps(a, b); }
inline BVec VFmadd(BVec a, BVec b, BVec c) { return _mm256_fmadd_ps(a, b, c); }  // a b + c
inline BVec VSet1(float v) { return _mm256_set1_ps(v); }
inline BVec VBroadcast(const float* p) { return _mm256_broadcast_ss(p); }
inline BVec VZero() { return _mm256_setzero_ps(); }
// lane(0), ..., lane(7) in lanes 0 to 7.
template <typename F>
inline BVec VFromLanes(const F& lane) {
  return _mm256_setr_ps(lane(0), lane(1), lane(2), lane(3), lane(4), lane(5), lane(6), lane(7));
}
#endif

}  // namespace zdepth::nn::ZDEPTH_BLOCKED_NS

#endif  // ZDEPTH_BLOCKED_BUILT

#endif  // ZDEPTH_SRC_NN_CONV_BLOCKED_VECTOR_H_
