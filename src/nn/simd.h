#ifndef ZDEPTH_SRC_NN_SIMD_H_
#define ZDEPTH_SRC_NN_SIMD_H_

// The one place the AVX-512 intrinsics are included. GCC 12's avx512fintrin.h builds some
// intrinsics (_mm512_min_ps, _mm512_scalef_ps, ...) on a self-initialised "undefined" vector
// and then warns -Wmaybe-uninitialized wherever they are inlined (GCC bug 105593, fixed in
// GCC 13); the header's lines are marked as exempt so that our own code stays -Wall clean.

#if defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif

#endif  // ZDEPTH_SRC_NN_SIMD_H_
