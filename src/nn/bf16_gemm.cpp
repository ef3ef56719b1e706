#include "src/nn/bf16_gemm.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "src/nn/bf16.h"
#include "src/nn/conv_precision.h"
#include "src/nn/simd.h"  // immintrin.h, where the build has vector instructions

namespace zdepth::nn {
namespace {

// Register tile kMr x kNr: 8 rows x 2 vectors of 16 float sums (16 accumulators). Cache
// blocks: kKc reductions (kKc / 2 pairs; even, so a block starts on a pair) x kNc columns of
// packed B, 512 KB (L2); one B panel (kKc / 2 x kNr words) is 16 KB (L1); kMc rows of A per
// pass over the B block.
constexpr int kMr = 8, kNr = 32;
constexpr int kKc = 256, kNc = 1024, kMc = 96;
static_assert(kKc % 2 == 0 && kNc % kNr == 0 && kMc % kMr == 0, "blocks must hold whole pairs and tiles");

// op(A)(i, p), read as float.
inline float ElementA(const GemmOperand& a, int i, int p) {
  return a.transposed ? a.data[static_cast<std::ptrdiff_t>(p) * a.ld + i]
                      : a.data[static_cast<std::ptrdiff_t>(i) * a.ld + p];
}

// All of op(A) as panels of kMr rows, each (k2 pairs, kMr words): word (ip k2 + q) kMr + r
// holds rows ip kMr + r's pair q; rows past m and the partner of an odd k's last one are 0.
void PackA(const GemmOperand& a, int m, int k, std::uint32_t* out) {
  const int k2 = (k + 1) / 2, panels = (m + kMr - 1) / kMr;
#pragma omp parallel for schedule(static) if (static_cast<std::int64_t>(m) * k > 65536)
  for (int ip = 0; ip < panels; ++ip) {
    std::uint32_t* panel = out + static_cast<std::ptrdiff_t>(ip) * k2 * kMr;
    for (int r = 0; r < kMr; ++r) {
      const int i = ip * kMr + r;
      for (int q = 0; q < k2; ++q) {
        const int p = 2 * q;
        panel[static_cast<std::ptrdiff_t>(q) * kMr + r] =
            i < m ? Bf16Pair(ElementA(a, i, p), p + 1 < k ? ElementA(a, i, p + 1) : 0.0f) : 0u;
      }
    }
  }
}

#if defined(__AVX512BF16__)
// dst rows t = 0..7 (dst_stride apart) = the columns of the 8 x 8 block of 32-bit words whose
// rows u start src_stride apart: dst[t][u] = src[u][t]. Shuffles only: the words' bits pass
// unchanged.
inline void Transpose8x8(const std::uint32_t* src, int src_stride, std::uint32_t* dst, int dst_stride) {
  __m256 r[8];
  for (int u = 0; u < 8; ++u)
    r[u] = _mm256_castsi256_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(src + static_cast<std::ptrdiff_t>(u) * src_stride)));
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
  const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
  const __m256 u0 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0)), u1 = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u2 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0)), u3 = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u4 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(1, 0, 1, 0)), u5 = _mm256_shuffle_ps(t4, t6, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 u6 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(1, 0, 1, 0)), u7 = _mm256_shuffle_ps(t5, t7, _MM_SHUFFLE(3, 2, 3, 2));
  const __m256 out[8] = {_mm256_permute2f128_ps(u0, u4, 0x20), _mm256_permute2f128_ps(u1, u5, 0x20),
                         _mm256_permute2f128_ps(u2, u6, 0x20), _mm256_permute2f128_ps(u3, u7, 0x20),
                         _mm256_permute2f128_ps(u0, u4, 0x31), _mm256_permute2f128_ps(u1, u5, 0x31),
                         _mm256_permute2f128_ps(u2, u6, 0x31), _mm256_permute2f128_ps(u3, u7, 0x31)};
  for (int t = 0; t < 8; ++t)
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + static_cast<std::ptrdiff_t>(t) * dst_stride),
                        _mm256_castps_si256(out[t]));
}
#endif

// A float block of op(B) (kc x nc, in `layout`) -> panels of kNr columns, each (kc2 pairs,
// kNr words): word (jp kc2 + q) kNr + c holds column jp kNr + c's pair q.
void PackB(Bf16BOperand::Layout layout, const float* block, int kc, int nc, bool native, std::uint32_t* out) {
  const int kc2 = (kc + 1) / 2, panels = (nc + kNr - 1) / kNr;
  const bool rows = layout == Bf16BOperand::Layout::kRows;
  // op(B)(p, j) of the block; 0 past its edges.
  auto at = [&](int p, int j) -> float {
    if (p >= kc || j >= nc) return 0.0f;
    return rows ? block[static_cast<std::ptrdiff_t>(p) * nc + j] : block[static_cast<std::ptrdiff_t>(j) * kc + p];
  };
#pragma omp parallel for schedule(static) if (static_cast<std::int64_t>(kc) * nc > 65536)
  for (int jp = 0; jp < panels; ++jp) {
    const int jr = jp * kNr, cols = std::min(kNr, nc - jr);
    std::uint32_t* panel = out + static_cast<std::ptrdiff_t>(jp) * kc2 * kNr;
#if defined(__AVX512BF16__)
    // Vector casts: GCC's bf16 vector types convert to and from integer vectors of their size.
    if (native && rows && cols == kNr) {
      // Two rows of 16 floats -> 16 words (even row low, odd row high) per half panel.
      for (int q = 0; q < kc2; ++q) {
        const float* even = block + static_cast<std::ptrdiff_t>(2 * q) * nc + jr;
        const float* odd = even + nc;
        for (int h = 0; h < kNr; h += 16) {
          const __m512 e = _mm512_loadu_ps(even + h);
          const __m512 o = 2 * q + 1 < kc ? _mm512_loadu_ps(odd + h) : _mm512_setzero_ps();
          const __m512i lo = _mm512_cvtepu16_epi32((__m256i)_mm512_cvtneps_pbh(e));
          const __m512i hi = _mm512_cvtepu16_epi32((__m256i)_mm512_cvtneps_pbh(o));
          _mm512_storeu_si512(panel + static_cast<std::ptrdiff_t>(q) * kNr + h,
                              _mm512_or_si512(lo, _mm512_slli_epi32(hi, 16)));
        }
      }
      continue;
    }
    if (native && !rows && kc % 16 == 0) {
      // Each column's kc floats are its kc2 pairs in memory order: converted 16 at a time into
      // 8 words, then the panel's (pair, column) words by 8 x 8 transposes.
      alignas(64) std::uint32_t pairs[kNr][kKc / 2];
      for (int c = 0; c < kNr; ++c) {
        if (c >= cols) {
          std::fill(pairs[c], pairs[c] + kc2, 0u);
          continue;
        }
        const float* src = block + static_cast<std::ptrdiff_t>(jr + c) * kc;
        for (int q = 0; q < kc2; q += 8)
          _mm256_storeu_si256(reinterpret_cast<__m256i*>(pairs[c] + q),
                              (__m256i)_mm512_cvtneps_pbh(_mm512_loadu_ps(src + 2 * q)));
      }
      for (int q = 0; q < kc2; q += 8)
        for (int c = 0; c < kNr; c += 8)
          Transpose8x8(&pairs[c][q], kKc / 2, panel + static_cast<std::ptrdiff_t>(q) * kNr + c, kNr);
      continue;
    }
#endif
    (void)native;
    (void)cols;
    for (int q = 0; q < kc2; ++q)
      for (int c = 0; c < kNr; ++c)
        panel[static_cast<std::ptrdiff_t>(q) * kNr + c] = Bf16Pair(at(2 * q, jr + c), at(2 * q + 1, jr + c));
  }
}

// tile (kMr, kNr) = sum over the kc2 pairs of the panels' products.
void MicroKernelPortable(int kc2, const std::uint32_t* a, const std::uint32_t* b, float* tile) {
  float acc[kMr][kNr] = {};
  for (int q = 0; q < kc2; ++q, a += kMr, b += kNr)
    for (int r = 0; r < kMr; ++r) {
      const float a0 = Bf16ToFloat(static_cast<std::uint16_t>(a[r])), a1 = Bf16ToFloat(static_cast<std::uint16_t>(a[r] >> 16));
      for (int c = 0; c < kNr; ++c) {
        const float b0 = Bf16ToFloat(static_cast<std::uint16_t>(b[c])), b1 = Bf16ToFloat(static_cast<std::uint16_t>(b[c] >> 16));
        acc[r][c] = (acc[r][c] + a1 * b1) + a0 * b0;
      }
    }
  for (int r = 0; r < kMr; ++r)
    for (int c = 0; c < kNr; ++c) tile[r * kNr + c] = acc[r][c];
}

#if defined(__AVX512BF16__)
void MicroKernelNative(int kc2, const std::uint32_t* a, const std::uint32_t* b, float* tile) {
  __m512 acc[kMr][2];
  for (int r = 0; r < kMr; ++r) acc[r][0] = acc[r][1] = _mm512_setzero_ps();
  for (int q = 0; q < kc2; ++q, a += kMr, b += kNr) {
    const __m512bh b0 = (__m512bh)_mm512_loadu_si512(b);
    const __m512bh b1 = (__m512bh)_mm512_loadu_si512(b + 16);
    for (int r = 0; r < kMr; ++r) {
      const __m512bh ar = (__m512bh)_mm512_set1_epi32(static_cast<int>(a[r]));
      acc[r][0] = _mm512_dpbf16_ps(acc[r][0], ar, b0);
      acc[r][1] = _mm512_dpbf16_ps(acc[r][1], ar, b1);
    }
  }
  for (int r = 0; r < kMr; ++r) {
    _mm512_storeu_ps(tile + r * kNr, acc[r][0]);
    _mm512_storeu_ps(tile + r * kNr + 16, acc[r][1]);
  }
}
#endif

}  // namespace

Bf16BOperand Bf16BOperand::Matrix(const GemmOperand& b) {
  Bf16BOperand op;
  op.layout = b.transposed ? Layout::kColumns : Layout::kRows;
  op.fill = [b](int p0, int kc, int j0, int nc, float* block) {
    // Stored rows are op(B)'s rows (kRows) or its columns (kColumns): copied as they lie.
    const int rows = b.transposed ? nc : kc, cols = b.transposed ? kc : nc;
    const int r0 = b.transposed ? j0 : p0, c0 = b.transposed ? p0 : j0;
    for (int r = 0; r < rows; ++r)
      std::copy(b.data + static_cast<std::ptrdiff_t>(r0 + r) * b.ld + c0,
                b.data + static_cast<std::ptrdiff_t>(r0 + r) * b.ld + c0 + cols,
                block + static_cast<std::ptrdiff_t>(r) * cols);
  };
  return op;
}

void Bf16Gemm(int m, int n, int k, const GemmOperand& a, const Bf16BOperand& b, float* c, int ldc, bool accumulate,
              Bf16Kernel kernel) {
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {
    if (!accumulate)
      for (int i = 0; i < m; ++i) std::fill(c + static_cast<std::ptrdiff_t>(i) * ldc, c + static_cast<std::ptrdiff_t>(i) * ldc + n, 0.0f);
    return;
  }
  const bool native = kernel == Bf16Kernel::kNative && Bf16Native();
  auto micro = &MicroKernelPortable;
#if defined(__AVX512BF16__)
  if (native) micro = &MicroKernelNative;
#endif
  const int k2 = (k + 1) / 2;
  thread_local std::vector<std::uint32_t> packed_a, packed_b;
  thread_local std::vector<float> block;
  packed_a.resize(static_cast<std::size_t>((m + kMr - 1) / kMr) * kMr * k2);
  packed_b.resize(static_cast<std::size_t>(kNc) * (kKc / 2));
  block.resize(static_cast<std::size_t>(kNc) * kKc);
  PackA(a, m, k, packed_a.data());
  for (int j0 = 0; j0 < n; j0 += kNc) {
    const int nc = std::min(kNc, n - j0), col_panels = (nc + kNr - 1) / kNr;
    for (int p0 = 0; p0 < k; p0 += kKc) {
      const int kc = std::min(kKc, k - p0), kc2 = (kc + 1) / 2, q0 = p0 / 2;
      const bool add = accumulate || p0 > 0;
      b.fill(p0, kc, j0, nc, block.data());
      PackB(b.layout, block.data(), kc, nc, native, packed_b.data());
      const std::uint32_t* pb = packed_b.data();
      for (int i0 = 0; i0 < m; i0 += kMc) {
        const int mc = std::min(kMc, m - i0), row_panels = (mc + kMr - 1) / kMr;
        const std::uint32_t* pa = packed_a.data() + (static_cast<std::ptrdiff_t>(i0 / kMr) * k2 + q0) * kMr;
        // Every tile of the block is one task: column panels outer, so a thread's run of row
        // panels reuses its B panel from L1.
#pragma omp parallel for collapse(2) schedule(static) if (static_cast<std::int64_t>(mc) * nc * kc > 262144)
        for (int jp = 0; jp < col_panels; ++jp)
          for (int ir = 0; ir < row_panels; ++ir) {
            const int jr = jp * kNr, cols = std::min(kNr, nc - jr);
            const int rows = std::min(kMr, mc - ir * kMr);
            alignas(64) float tile[kMr * kNr];
            micro(kc2, pa + static_cast<std::ptrdiff_t>(ir) * k2 * kMr, pb + static_cast<std::ptrdiff_t>(jp) * kc2 * kNr,
                  tile);
            StoreTile(tile, kNr, rows, cols, add, c + static_cast<std::ptrdiff_t>(i0 + ir * kMr) * ldc + j0 + jr, ldc);
          }
      }
    }
  }
}

}  // namespace zdepth::nn
