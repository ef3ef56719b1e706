#include "src/nn/sgemm.h"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace zdepth::nn {
namespace {

constexpr int kMr = 6, kNr = 16;         // register tile
constexpr int kKc = 256, kMc = 96, kNc = 1024;  // cache blocks: B block 1 MB, A block 96 KB

// A rows [i0, i0 + mc), reduction [p0, p0 + kc) -> panels of kMr rows, each (kc, kMr), zero-padded.
void PackA(const GemmOperand& a, int i0, int mc, int p0, int kc, float* out) {
  for (int ir = 0; ir < mc; ir += kMr) {
    const int rows = std::min(kMr, mc - ir);
    float* panel = out + static_cast<std::ptrdiff_t>(ir) * kc;
    if (a.transposed) {  // op(A)(i, p) = stored(p, i): rows of the panel are contiguous
      for (int p = 0; p < kc; ++p) {
        const float* src = a.data + static_cast<std::ptrdiff_t>(p0 + p) * a.ld + i0 + ir;
        for (int r = 0; r < kMr; ++r) panel[p * kMr + r] = r < rows ? src[r] : 0.0f;
      }
    } else {  // read each row contiguously, write with stride kMr
      for (int r = 0; r < kMr; ++r) {
        if (r >= rows) {
          for (int p = 0; p < kc; ++p) panel[p * kMr + r] = 0.0f;
          continue;
        }
        const float* src = a.data + static_cast<std::ptrdiff_t>(i0 + ir + r) * a.ld + p0;
        for (int p = 0; p < kc; ++p) panel[p * kMr + r] = src[p];
      }
    }
  }
}

// B reduction [p0, p0 + kc), columns [j0, j0 + nc) -> panels of kNr columns, each (kc, kNr).
void PackB(const GemmOperand& b, int p0, int kc, int j0, int nc, float* out) {
  const int panels = (nc + kNr - 1) / kNr;
#pragma omp parallel for schedule(static) if (static_cast<std::int64_t>(kc) * nc > 65536)
  for (int jp = 0; jp < panels; ++jp) {
    const int jr = jp * kNr, cols = std::min(kNr, nc - jr);
    float* panel = out + static_cast<std::ptrdiff_t>(jr) * kc;
    if (b.transposed) {  // op(B)(p, j) = stored(j, p): read each stored row contiguously
      for (int c = 0; c < kNr; ++c) {
        if (c >= cols) {
          for (int p = 0; p < kc; ++p) panel[p * kNr + c] = 0.0f;
          continue;
        }
        const float* src = b.data + static_cast<std::ptrdiff_t>(j0 + jr + c) * b.ld + p0;
        for (int p = 0; p < kc; ++p) panel[p * kNr + c] = src[p];
      }
    } else if (cols == kNr) {
      for (int p = 0; p < kc; ++p) {
        const float* src = b.data + static_cast<std::ptrdiff_t>(p0 + p) * b.ld + j0 + jr;
        float* dst = panel + p * kNr;
        for (int c = 0; c < kNr; ++c) dst[c] = src[c];  // a fixed-length loop: two vector moves, no memmove call
      }
    } else {
      for (int p = 0; p < kc; ++p) {
        const float* src = b.data + static_cast<std::ptrdiff_t>(p0 + p) * b.ld + j0 + jr;
        float* dst = panel + p * kNr;
        for (int c = 0; c < kNr; ++c) dst[c] = c < cols ? src[c] : 0.0f;
      }
    }
  }
}

// tile (kMr, kNr) = sum_p a_panel(p, :)^T b_panel(p, :)
void MicroKernel(int kc, const float* a, const float* b, float* tile) {
#if defined(__AVX2__) && defined(__FMA__)
  __m256 acc[kMr][2];
  for (int r = 0; r < kMr; ++r) acc[r][0] = acc[r][1] = _mm256_setzero_ps();
  for (int p = 0; p < kc; ++p, a += kMr, b += kNr) {
    const __m256 b0 = _mm256_loadu_ps(b), b1 = _mm256_loadu_ps(b + 8);
    for (int r = 0; r < kMr; ++r) {
      const __m256 ar = _mm256_broadcast_ss(a + r);
      acc[r][0] = _mm256_fmadd_ps(ar, b0, acc[r][0]);
      acc[r][1] = _mm256_fmadd_ps(ar, b1, acc[r][1]);
    }
  }
  for (int r = 0; r < kMr; ++r) {
    _mm256_storeu_ps(tile + r * kNr, acc[r][0]);
    _mm256_storeu_ps(tile + r * kNr + 8, acc[r][1]);
  }
#else
  float acc[kMr][kNr] = {};
  for (int p = 0; p < kc; ++p, a += kMr, b += kNr)
    for (int r = 0; r < kMr; ++r)
      for (int c = 0; c < kNr; ++c) acc[r][c] += a[r] * b[c];
  for (int r = 0; r < kMr; ++r)
    for (int c = 0; c < kNr; ++c) tile[r * kNr + c] = acc[r][c];
#endif
}

// c[i * ldc + j] += sum_p a_i[p] b_j[p] for an I x J tile (I, J <= 3 x 4).
template <int I, int J>
void DotTile(int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc) {
  int p = 0;
  float sum[I][J] = {};
#if defined(__AVX2__) && defined(__FMA__)
  __m256 acc[I][J];
  for (int i = 0; i < I; ++i)
    for (int j = 0; j < J; ++j) acc[i][j] = _mm256_setzero_ps();
  for (; p + 8 <= k; p += 8) {
    __m256 av[I];
    for (int i = 0; i < I; ++i) av[i] = _mm256_loadu_ps(a + static_cast<std::ptrdiff_t>(i) * lda + p);
    for (int j = 0; j < J; ++j) {
      const __m256 bv = _mm256_loadu_ps(b + static_cast<std::ptrdiff_t>(j) * ldb + p);
      for (int i = 0; i < I; ++i) acc[i][j] = _mm256_fmadd_ps(av[i], bv, acc[i][j]);
    }
  }
  for (int i = 0; i < I; ++i)
    for (int j = 0; j < J; ++j) {
      alignas(32) float lanes[8];
      _mm256_store_ps(lanes, acc[i][j]);
      sum[i][j] = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
    }
#endif
  for (; p < k; ++p)
    for (int i = 0; i < I; ++i)
      for (int j = 0; j < J; ++j) sum[i][j] += a[static_cast<std::ptrdiff_t>(i) * lda + p] * b[static_cast<std::ptrdiff_t>(j) * ldb + p];
  for (int i = 0; i < I; ++i)
    for (int j = 0; j < J; ++j) c[static_cast<std::ptrdiff_t>(i) * ldc + j] += sum[i][j];
}

using DotTileFn = void (*)(int, const float*, int, const float*, int, float*, int);
constexpr DotTileFn kDotTiles[3][4] = {
    {&DotTile<1, 1>, &DotTile<1, 2>, &DotTile<1, 3>, &DotTile<1, 4>},
    {&DotTile<2, 1>, &DotTile<2, 2>, &DotTile<2, 3>, &DotTile<2, 4>},
    {&DotTile<3, 1>, &DotTile<3, 2>, &DotTile<3, 3>, &DotTile<3, 4>},
};

}  // namespace

void SgemmNT(int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc) {
  if (m <= 0 || n <= 0 || k <= 0) return;
  // Reduction blocks of kDotBlock keep a tile's 7 rows in L1; the outer loop over B's rows
  // streams each block of B once while A's block stays in L2. Block sums are added in order,
  // so the result does not depend on the thread count.
  constexpr int kDotBlock = 1024;
  const int col_tiles = (n + 3) / 4;
  for (int p0 = 0; p0 < k; p0 += kDotBlock) {
    const int kc = std::min(kDotBlock, k - p0);
#pragma omp parallel for schedule(static) if (col_tiles >= 2 && static_cast<std::int64_t>(m) * n * kc > 262144)
    for (int t = 0; t < col_tiles; ++t) {
      const int j = 4 * t, cols = std::min(4, n - j);
      for (int i = 0; i < m; i += 3) {
        const int rows = std::min(3, m - i);
        kDotTiles[rows - 1][cols - 1](kc, a + static_cast<std::ptrdiff_t>(i) * lda + p0, lda,
                                      b + static_cast<std::ptrdiff_t>(j) * ldb + p0, ldb,
                                      c + static_cast<std::ptrdiff_t>(i) * ldc + j, ldc);
      }
    }
  }
}

void Sgemm(int m, int n, int k, const GemmOperand& a, const GemmOperand& b, float* c, int ldc, bool accumulate) {
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {
    if (!accumulate)
      for (int i = 0; i < m; ++i) std::fill(c + static_cast<std::ptrdiff_t>(i) * ldc, c + i * static_cast<std::ptrdiff_t>(ldc) + n, 0.0f);
    return;
  }
  thread_local std::vector<float> packed_a, packed_b;
  packed_a.resize(static_cast<std::size_t>(kMc + kMr) * kKc);
  packed_b.resize(static_cast<std::size_t>(kNc + kNr) * kKc);
  for (int j0 = 0; j0 < n; j0 += kNc) {
    const int nc = std::min(kNc, n - j0);
    for (int p0 = 0; p0 < k; p0 += kKc) {
      const int kc = std::min(kKc, k - p0);
      const bool add = accumulate || p0 > 0;
      PackB(b, p0, kc, j0, nc, packed_b.data());
      for (int i0 = 0; i0 < m; i0 += kMc) {
        const int mc = std::min(kMc, m - i0);
        PackA(a, i0, mc, p0, kc, packed_a.data());
        const int col_panels = (nc + kNr - 1) / kNr;
        const float* pa = packed_a.data();
        const float* pb = packed_b.data();
#pragma omp parallel for schedule(static) if (col_panels >= 8 && static_cast<std::int64_t>(mc) * nc * kc > 262144)
        for (int jp = 0; jp < col_panels; ++jp) {
          const int jr = jp * kNr, cols = std::min(kNr, nc - jr);
          alignas(32) float tile[kMr * kNr];
          for (int ir = 0; ir < mc; ir += kMr) {
            const int rows = std::min(kMr, mc - ir);
            MicroKernel(kc, pa + static_cast<std::ptrdiff_t>(ir) * kc, pb + static_cast<std::ptrdiff_t>(jr) * kc, tile);
            StoreTile(tile, kNr, rows, cols, add, c + static_cast<std::ptrdiff_t>(i0 + ir) * ldc + j0 + jr, ldc);
          }
        }
      }
    }
  }
}

}  // namespace zdepth::nn
