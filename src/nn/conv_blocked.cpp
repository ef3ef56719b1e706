#include "src/nn/conv_blocked.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "src/nn/conv_kernels.h"

namespace zdepth::nn {

#if defined(__AVX2__) && defined(__FMA__)

namespace {

constexpr int kB = 8;  // channels per block = AVX2 lanes
// Accumulators per register tile: 12 of AVX2's 16 vector registers. With AVX-512VL the same
// 256-bit instructions have 32 registers, and tiles of 24 need fewer loads per FMA (4 output
// blocks: 4 weight vectors + 6 broadcasts per 24 FMAs instead of 4 + 3 per 12; Zen 4,
// 512 x 256, batch 4, the three passes of every DepthNet layer: 1391 against 1720 ms and 1515
// against 1618 in two interleaved pairs of layer_passes_benchmark runs).
#if defined(__AVX512VL__)
constexpr int kTileAccumulators = 24;
#else
constexpr int kTileAccumulators = 12;
#endif
constexpr std::size_t kWeightChunkBytes = 192 * 1024;  // of Zen 1's 512 KB L2 per core

int Blocks(int channels) { return (channels + kB - 1) / kB; }

// The blocked problem: in_b (N, ib, Hp, Wp, 8) -> out_b (N, ob, Ho, Wt, 8), kh x kw taps at
// stride st: out pixel (y, x) reads in_b rows oy + st y + ky, columns ox + st x + kx. in_b holds
// the tensor with `pad` zero rows and columns around (k = kh = kw for the square kernels).
struct Blocked {
  int n, ib, ob, ho, wt, k, hp, wp, st;
  int kh, kw, oy = 0, ox = 0, pad;
  int il;  // input channels in the last input block (1 to 8): dW skips the block's zero channels
  std::size_t wstride = 0;  // > 0: image n convolves with the weights at w_b + n wstride (Winograd's 16 products)
  int channels_in(int block) const { return block == ib - 1 ? il : kB; }
  std::size_t in_image() const { return static_cast<std::size_t>(ib) * hp * wp * kB; }
  std::size_t out_image() const { return static_cast<std::size_t>(ob) * ho * wt * kB; }
  std::size_t weight_block() const { return static_cast<std::size_t>(ib) * kh * kw * kB * kB; }  // one ob
};

// Input (height, width) with "same" padding p = (k-1)/2 around: Hp = H + 2p rows hold every
// row a stride-1 or stride-2 output reads.
Blocked MakeBlocked(int batch, int in_channels, int out_channels, int height, int width, int k, int stride) {
  Blocked b;
  b.n = batch;
  b.ib = Blocks(in_channels);
  b.il = in_channels - (b.ib - 1) * kB;
  b.ob = Blocks(out_channels);
  b.k = b.kh = b.kw = k;
  b.st = stride;
  const int p = (k - 1) / 2;
  b.pad = p;
  b.ho = (height + 2 * p - k) / stride + 1;
  b.wt = (width + 2 * p - k) / stride + 1;
  b.hp = height + 2 * p;
  b.wp = width + 2 * p;
  return b;
}

// in (N, C, H, W) NCHW -> in_b with p = (k-1)/2 zero rows/columns around (and zero channels
// past C, zero columns past W).
void ToBlocked(const float* in, int channels, int height, int width, const Blocked& b, float* in_b) {
  const int p = b.pad;
  const std::int64_t rows = static_cast<std::int64_t>(b.n) * b.ib * b.hp;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int yp = static_cast<int>(r % b.hp), cb = static_cast<int>((r / b.hp) % b.ib);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(b.hp) * b.ib));
    float* dst = in_b + static_cast<std::size_t>(r) * b.wp * kB;
    std::memset(dst, 0, sizeof(float) * b.wp * kB);
    const int y = yp - p;
    if (y < 0 || y >= height) continue;
    for (int c = 0; c < kB; ++c) {
      const int ch = cb * kB + c;
      if (ch >= channels) break;
      const float* src = in + ((static_cast<std::size_t>(n) * channels + ch) * height + y) * width;
      float* d = dst + static_cast<std::size_t>(p) * kB + c;
      for (int x = 0; x < width; ++x) d[static_cast<std::size_t>(x) * kB] = src[x];
    }
  }
}

// Output blocks go in groups of 4, then 2, then 1 (a register tile covers one group); the
// group holding block ob.
void GroupOf(int ob, int blocks, int* ob0, int* nb) {
  const int full = blocks / 4 * 4;
  if (ob < full) {
    *ob0 = ob / 4 * 4;
    *nb = 4;
  } else if (blocks - full >= 2 && ob < full + 2) {
    *ob0 = full;
    *nb = 2;
  } else {
    *ob0 = ob;
    *nb = 1;
  }
}

// w_b: per group (starting ob0 * weight_block() floats in), [ib][ky][kx][i][nb][o] =
// value(o_channel, i_channel, ky, kx), zero past the channel counts: one pointer and
// immediate offsets reach a tile's weight vectors. f(ob, i_channel, ky, kx, offset) for every
// run of that layout, the 8 output channels ob * 8 + o at offset + o; output blocks split
// between the threads.
template <typename F>
void ForEachPackedRun(const Blocked& b, F&& f) {
#pragma omp parallel for schedule(static)
  for (int ob = 0; ob < b.ob; ++ob) {
    int ob0, nb;
    GroupOf(ob, b.ob, &ob0, &nb);
    for (int ib = 0; ib < b.ib; ++ib)
      for (int ky = 0; ky < b.kh; ++ky)
        for (int kx = 0; kx < b.kw; ++kx) {
          const std::size_t tap = ob0 * b.weight_block() +
                                  ((static_cast<std::size_t>(ib) * b.kh + ky) * b.kw + kx) * kB * nb * kB +
                                  (ob - ob0) * kB;
          for (int i = 0; i < kB; ++i) f(ob, ib * kB + i, ky, kx, tap + i * nb * kB);
        }
  }
}

template <typename F>
void PackWeights(int out_channels, int in_channels, const Blocked& b, F&& value, float* w_b) {
  ForEachPackedRun(b, [&](int ob, int ic, int ky, int kx, std::size_t at) {
    for (int o = 0; o < kB; ++o) {
      const int oc = ob * kB + o;
      w_b[at + o] = (oc < out_channels && ic < in_channels) ? value(oc, ic, ky, kx) : 0.0f;
    }
  });
}

// One tile: UR pixels (x0 ..) of row y, NB output blocks (ob0 ..), the whole reduction; the
// last input block's zero channels are skipped (enc1a has 3 of 8).
template <int NB, int UR, int ST>
inline void Tile(const Blocked& b, const float* in_image, const float* w_b, int ob0, int y, int x0, int ib0, int ib1,
                 float* out_image) {
  constexpr int P = ST * kB;  // floats between the tile's consecutive input pixels
  __m256 acc[NB][UR];
#pragma GCC unroll 4
  for (int ii = 0; ii < NB; ++ii) {
    const float* o = out_image + ((static_cast<std::size_t>(ob0 + ii) * b.ho + y) * b.wt + x0) * kB;
#pragma GCC unroll 24
    for (int jj = 0; jj < UR; ++jj) acc[ii][jj] = ib0 == 0 ? _mm256_setzero_ps() : _mm256_load_ps(o + jj * kB);
  }
  const std::size_t wblock = b.weight_block();
  const std::size_t plane = static_cast<std::size_t>(b.hp) * b.wp * kB;
  const int kh = b.kh, kw = b.kw;
  for (int ib = ib0; ib < ib1; ++ib) {
    const int ni = b.channels_in(ib);
    const float* ip_c = in_image + ib * plane;
    const float* wp_c = w_b + static_cast<std::size_t>(ob0) * wblock + static_cast<std::size_t>(ib) * kh * kw * kB * NB * kB;
    for (int ky = 0; ky < kh; ++ky) {
      const float* ip_row = ip_c + (static_cast<std::size_t>(b.oy + ST * y + ky) * b.wp + b.ox + ST * x0) * kB;
      const float* wp_row = wp_c + static_cast<std::size_t>(ky) * kw * kB * NB * kB;
      for (int kx = 0; kx < kw; ++kx) {
        const float* ip = ip_row + kx * kB;
        const float* wp = wp_row + kx * kB * NB * kB;
#pragma GCC unroll 2
        for (int i = 0; i < ni; ++i) {
          if constexpr (NB == 4 && UR <= 3) {
            // UR broadcast pixels + 1 weight vector at a time + 4 UR accumulators <= 16 registers.
            const __m256 v0 = _mm256_broadcast_ss(ip + i);
            __m256 v1 = v0, v2 = v0;
            if constexpr (UR > 1) v1 = _mm256_broadcast_ss(ip + P + i);
            if constexpr (UR > 2) v2 = _mm256_broadcast_ss(ip + 2 * P + i);
#pragma GCC unroll 4
            for (int ii = 0; ii < NB; ++ii) {
              const __m256 w = _mm256_load_ps(wp + (i * NB + ii) * kB);
              acc[ii][0] = _mm256_fmadd_ps(v0, w, acc[ii][0]);
              if constexpr (UR > 1) acc[ii][1] = _mm256_fmadd_ps(v1, w, acc[ii][1]);
              if constexpr (UR > 2) acc[ii][2] = _mm256_fmadd_ps(v2, w, acc[ii][2]);
            }
          } else {
            // NB weight vectors + 1 broadcast pixel at a time + NB UR accumulators.
            __m256 w[NB];
#pragma GCC unroll 4
            for (int ii = 0; ii < NB; ++ii) w[ii] = _mm256_load_ps(wp + (i * NB + ii) * kB);
#pragma GCC unroll 24
            for (int jj = 0; jj < UR; ++jj) {
              const __m256 v = _mm256_broadcast_ss(ip + jj * P + i);
#pragma GCC unroll 4
              for (int ii = 0; ii < NB; ++ii) acc[ii][jj] = _mm256_fmadd_ps(v, w[ii], acc[ii][jj]);
            }
          }
        }
      }
    }
  }
#pragma GCC unroll 4
  for (int ii = 0; ii < NB; ++ii) {
    float* o = out_image + ((static_cast<std::size_t>(ob0 + ii) * b.ho + y) * b.wt + x0) * kB;
#pragma GCC unroll 24
    for (int jj = 0; jj < UR; ++jj) _mm256_store_ps(o + jj * kB, acc[ii][jj]);
  }
}

// A row's tail of r < UR pixels: the same tile with r columns.
template <int NB, int UR, int ST>
void TailTile(int r, const Blocked& b, const float* in_image, const float* w_b, int ob0, int y, int x0, int ib0,
              int ib1, float* out_image) {
  if constexpr (UR > 1) {
    if (r == UR - 1) return Tile<NB, UR - 1, ST>(b, in_image, w_b, ob0, y, x0, ib0, ib1, out_image);
    return TailTile<NB, UR - 1, ST>(r, b, in_image, w_b, ob0, y, x0, ib0, ib1, out_image);
  }
}

// All tiles of a group of NB output blocks on row y of image n.
template <int NB, int UR, int ST>
void Row(const Blocked& b, const float* in_b, const float* w_b, int n, int ob0, int y, int ib0, int ib1, float* out_b) {
  const float* in_image = in_b + n * b.in_image();
  float* out_image = out_b + n * b.out_image();
  int x0 = 0;
  for (; x0 + UR <= b.wt; x0 += UR) Tile<NB, UR, ST>(b, in_image, w_b, ob0, y, x0, ib0, ib1, out_image);
  if (x0 < b.wt) TailTile<NB, UR, ST>(b.wt - x0, b, in_image, w_b, ob0, y, x0, ib0, ib1, out_image);
}

template <int ST>
void RowOfGroup(int nb, const Blocked& b, const float* in_b, const float* w_b, int n, int ob0, int y, int ib0, int ib1,
                float* out_b) {
  constexpr int A = kTileAccumulators;
  if (nb == 4)
    Row<4, A / 4, ST>(b, in_b, w_b, n, ob0, y, ib0, ib1, out_b);
  else if (nb == 2)
    Row<2, A / 2, ST>(b, in_b, w_b, n, ob0, y, ib0, ib1, out_b);
  else
    Row<1, A, ST>(b, in_b, w_b, n, ob0, y, ib0, ib1, out_b);
}

// out_b = conv(in_b, w_b): output blocks in groups of 4 (then 2, 1), items (n, group, row)
// split in fixed contiguous shares between the threads.
void BlockedCore(const Blocked& b, const float* in_b, const float* w_b, float* out_b) {
  struct Group {
    int ob0, nb;
  };
  std::vector<Group> groups;
  int ob = 0;
  for (; ob + 4 <= b.ob; ob += 4) groups.push_back({ob, 4});
  for (; ob + 2 <= b.ob; ob += 2) groups.push_back({ob, 2});
  for (; ob < b.ob; ++ob) groups.push_back({ob, 1});
  const int count = static_cast<int>(groups.size());
  const std::int64_t items = static_cast<std::int64_t>(b.n) * count * b.ho;
  // Input blocks in chunks whose weights (4 output blocks' worth) stay in L2 while every item
  // passes over them; later chunks add to the tile's partial sums in out_b.
  const int chunk = std::max<int>(1, static_cast<int>(kWeightChunkBytes / (4 * b.kh * b.kw * kB * kB * sizeof(float))));
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), id = omp_get_thread_num();
    // A fixed share of the items for every chunk: each output is summed by one thread, in
    // chunk order, with no barrier.
    const std::int64_t begin = items * id / nt, end = items * (id + 1) / nt;
    for (int ib0 = 0; ib0 < b.ib; ib0 += chunk) {
      const int ib1 = std::min(b.ib, ib0 + chunk);
      for (std::int64_t item = begin; item < end; ++item) {
        const int y = static_cast<int>(item % b.ho);
        const int g = static_cast<int>((item / b.ho) % count);
        const int n = static_cast<int>(item / (static_cast<std::int64_t>(b.ho) * count));
        const Group& gr = groups[g];
        const float* w = w_b + n * b.wstride;
        if (b.st == 1)
          RowOfGroup<1>(gr.nb, b, in_b, w, n, gr.ob0, y, ib0, ib1, out_b);
        else
          RowOfGroup<2>(gr.nb, b, in_b, w, n, gr.ob0, y, ib0, ib1, out_b);
      }
    }
  }
}

// out (N, C, H, W) from out_b: plain copy (+ bias, then act applied to the row while it is in
// L1), or added to. One item per blocked row
// (n, block, y), so the row's 8 channels are read from L1 rather than the whole block plane
// being streamed once per channel.
void FromBlocked(const float* out_b, const Blocked& b, int channels, int height, int width, const float* bias,
                 bool accumulate, float* out, Activation act = Activation::kIdentity, float act_scale = 1.0f) {
  const int blocks = Blocks(channels);
  const std::int64_t rows = static_cast<std::int64_t>(b.n) * blocks * height;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int y = static_cast<int>(r % height), cb = static_cast<int>((r / height) % blocks);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(height) * blocks));
    const float* row = out_b + n * b.out_image() + ((static_cast<std::size_t>(cb) * b.ho + y) * b.wt) * kB;
    for (int c = 0; c < kB; ++c) {
      const int ch = cb * kB + c;
      if (ch >= channels) break;
      const float* src = row + c;
      float* dst = out + ((static_cast<std::size_t>(n) * channels + ch) * height + y) * width;
      if (accumulate) {
        for (int x = 0; x < width; ++x) dst[x] += src[static_cast<std::size_t>(x) * kB];
      } else {
        const float bv = bias != nullptr ? bias[ch] : 0.0f;
        for (int x = 0; x < width; ++x) dst[x] = src[static_cast<std::size_t>(x) * kB] + bv;
        if (act != Activation::kIdentity) ActivationForward<float>(act, dst, dst, width, act_scale);
      }
    }
  }
}

// Winograd F(2x2, 3x3) (Lavin and Gray, "Fast Algorithms for Convolutional Neural Networks",
// 2016) for the 3x3 stride-1 layers with even H and W: each 2x2 block of outputs from the 4x4
// input tile around it as Y = A^T [ sum_i (G g_oi G^T) . (B^T d_i B) ] A, 16 products per
// (tile, o, i) instead of 36 multiplies. The 16 element-wise products are 16 channel GEMMs,
// run as 1x1 blocked convolutions (the Tile kernel above, kh = kw = 1) over the transformed
// tiles; the transforms work on whole blocks of 8 channels.
//   B^T = [1 0 -1 0; 0 1 1 0; 0 -1 1 0; 0 1 0 -1]   G = [1 0 0; .5 .5 .5; .5 -.5 .5; 0 0 1]
//   A^T = [1 1 1 0; 0 1 -1 -1]
// A k x k kernel with k = 2 S + 1 (5, 7) is split into S x S 3 x 3 sub-kernels at even
// offsets (2 a, 2 b), a, b < S: taps 0..2 in the first, then 2 a + 1 and 2 a + 2 in sub-kernel a
// (its first tap, 2 a, belongs to sub-kernel a - 1 and is zero here). Offsets of whole tiles
// mean every sub-kernel reads the same transformed tiles, shifted by (a, b) on the tile grid,
// so the 16 GEMMs become S x S-tap blocked convolutions over that grid:
// 16 S^2 products per 2 x 2 outputs against 4 k^2 multiplies (5 x 5: 64 against 100,
// 7 x 7: 144 against 196). The tile grid has S - 1 more rows and columns than the outputs'.
// Tile rows (n, ty) go in bands whose transformed tiles stay within kWinogradBandFloats
// (L3-sized), so the 16 products of a band are computed while its tiles are cached; for S > 1 a
// band stays in one image and holds S - 1 more tile rows, shared with the next band.
constexpr std::size_t kWinogradBandFloats = std::size_t{1} << 20;

int SubKernels(int k) { return (k - 1) / 2; }

// packed + xi pack_floats: the S x S-tap weights of product xi in PackWeights' layout for vb,
// tap (sa, sb) = (G g G^T)[a][c] for xi = 4 a + c and g the sub-kernel (sa, sb) of value(o, i,
// ., .), zero past the channel counts; transformed and packed in one pass over the weights.
template <typename F>
void WinogradWeights(int out_channels, int in_channels, const Blocked& vb, F&& value, float* packed,
                     std::size_t pack_floats) {
  // A run's 8 output channels in the 8 lanes: the 9 taps gathered, G g G^T as vector arithmetic.
  ForEachPackedRun(vb, [&](int ob, int i, int sa, int sb, std::size_t at) {
    const int valid = std::clamp(out_channels - ob * kB, 0, i < in_channels ? kB : 0);
    const int o0 = ob * kB;
    // Tap (p, q) of the run's sub-kernel in the 8 lanes; a full run is built in registers (8
    // scalar stores read back as one vector would stall on store forwarding).
    auto tap = [&](int p, int q) {
      if ((p == 0 && sa > 0) || (q == 0 && sb > 0) || valid == 0) return _mm256_setzero_ps();  // sub-kernel sa - 1's
      const int ky = 2 * sa + p, kx = 2 * sb + q;
      if (valid == kB)
        return _mm256_setr_ps(value(o0, i, ky, kx), value(o0 + 1, i, ky, kx), value(o0 + 2, i, ky, kx),
                              value(o0 + 3, i, ky, kx), value(o0 + 4, i, ky, kx), value(o0 + 5, i, ky, kx),
                              value(o0 + 6, i, ky, kx), value(o0 + 7, i, ky, kx));
      alignas(32) float g[kB] = {};
      for (int o = 0; o < valid; ++o) g[o] = value(o0 + o, i, ky, kx);
      return _mm256_load_ps(g);
    };
    const __m256 half = _mm256_set1_ps(0.5f);
    __m256 gg[4][3];
    for (int x = 0; x < 3; ++x) {
      const __m256 g0 = tap(0, x), g1 = tap(1, x), g2 = tap(2, x);
      const __m256 s02 = _mm256_add_ps(g0, g2);
      gg[0][x] = g0;
      gg[1][x] = _mm256_mul_ps(half, _mm256_add_ps(s02, g1));
      gg[2][x] = _mm256_mul_ps(half, _mm256_sub_ps(s02, g1));
      gg[3][x] = g2;
    }
    for (int r = 0; r < 4; ++r) {
      const __m256 s02 = _mm256_add_ps(gg[r][0], gg[r][2]);
      _mm256_store_ps(packed + (4 * r + 0) * pack_floats + at, gg[r][0]);
      _mm256_store_ps(packed + (4 * r + 1) * pack_floats + at, _mm256_mul_ps(half, _mm256_add_ps(s02, gg[r][1])));
      _mm256_store_ps(packed + (4 * r + 2) * pack_floats + at, _mm256_mul_ps(half, _mm256_sub_ps(s02, gg[r][1])));
      _mm256_store_ps(packed + (4 * r + 3) * pack_floats + at, gg[r][2]);
    }
  });
}

// Tile-grid rows [r0, r0 + rows) (r = n gh + ty, gh x gw tiles per image) of in_b (blocked as
// b, padded by S) -> v, the 16 transformed planes (N' = 16 images of vb: (ib, rows, gw, 8)
// each), v_xi = B^T d B of the 4 x 4 input at (2 ty, 2 tx).
void WinogradInput(const Blocked& b, const float* in_b, int gh, int gw, std::int64_t r0, int rows, float* v) {
  const int th = gh, tw = gw;
  const std::size_t plane = static_cast<std::size_t>(b.hp) * b.wp * kB;
  const std::size_t xi_stride = static_cast<std::size_t>(b.ib) * rows * tw * kB;
#pragma omp parallel for schedule(static)
  for (std::int64_t u = 0; u < static_cast<std::int64_t>(rows) * b.ib; ++u) {
    const int cb = static_cast<int>(u / rows), rr = static_cast<int>(u % rows);
    const std::int64_t r = r0 + rr;
    const int n = static_cast<int>(r / th), ty = static_cast<int>(r % th);
    const float* src = in_b + n * b.in_image() + cb * plane + static_cast<std::size_t>(2 * ty) * b.wp * kB;
    float* dst = v + (static_cast<std::size_t>(cb) * rows + rr) * tw * kB;
    for (int tx = 0; tx < tw; ++tx) {
      __m256 t[4][4];
#pragma GCC unroll 4
      for (int c = 0; c < 4; ++c) {
        const float* col = src + static_cast<std::size_t>(2 * tx + c) * kB;
        const __m256 d0 = _mm256_load_ps(col), d1 = _mm256_load_ps(col + b.wp * kB);
        const __m256 d2 = _mm256_load_ps(col + 2 * b.wp * kB), d3 = _mm256_load_ps(col + 3 * b.wp * kB);
        t[0][c] = _mm256_sub_ps(d0, d2);
        t[1][c] = _mm256_add_ps(d1, d2);
        t[2][c] = _mm256_sub_ps(d2, d1);
        t[3][c] = _mm256_sub_ps(d1, d3);
      }
      float* at = dst + static_cast<std::size_t>(tx) * kB;
#pragma GCC unroll 4
      for (int a = 0; a < 4; ++a) {
        _mm256_store_ps(at + (4 * a + 0) * xi_stride, _mm256_sub_ps(t[a][0], t[a][2]));
        _mm256_store_ps(at + (4 * a + 1) * xi_stride, _mm256_add_ps(t[a][1], t[a][2]));
        _mm256_store_ps(at + (4 * a + 2) * xi_stride, _mm256_sub_ps(t[a][2], t[a][1]));
        _mm256_store_ps(at + (4 * a + 3) * xi_stride, _mm256_sub_ps(t[a][1], t[a][3]));
      }
    }
  }
}

// m (16 planes (ob, rows, W/2, 8) of the band's products) -> out_b (blocked as b: N, ob, H, W,
// 8) rows 2 ty, 2 ty + 1 of the band's tile rows: Y = A^T m A.
void WinogradOutput(const Blocked& b, const float* m, std::int64_t r0, int rows, float* out_b) {
  const int th = b.ho / 2, tw = b.wt / 2;
  const std::size_t xi_stride = static_cast<std::size_t>(b.ob) * rows * tw * kB;
#pragma omp parallel for schedule(static)
  for (std::int64_t u = 0; u < static_cast<std::int64_t>(rows) * b.ob; ++u) {
    const int cb = static_cast<int>(u / rows), rr = static_cast<int>(u % rows);
    const std::int64_t r = r0 + rr;
    const int n = static_cast<int>(r / th), ty = static_cast<int>(r % th);
    const float* src = m + (static_cast<std::size_t>(cb) * rows + rr) * tw * kB;
    float* dst0 = out_b + n * b.out_image() + ((static_cast<std::size_t>(cb) * b.ho + 2 * ty) * b.wt) * kB;
    float* dst1 = dst0 + static_cast<std::size_t>(b.wt) * kB;
    for (int tx = 0; tx < tw; ++tx) {
      const float* at = src + static_cast<std::size_t>(tx) * kB;
      __m256 s0[4], s1[4];
#pragma GCC unroll 4
      for (int c = 0; c < 4; ++c) {
        const __m256 m0 = _mm256_load_ps(at + (0 + c) * xi_stride), m1 = _mm256_load_ps(at + (4 + c) * xi_stride);
        const __m256 m2 = _mm256_load_ps(at + (8 + c) * xi_stride), m3 = _mm256_load_ps(at + (12 + c) * xi_stride);
        s0[c] = _mm256_add_ps(_mm256_add_ps(m0, m1), m2);
        s1[c] = _mm256_sub_ps(_mm256_sub_ps(m1, m2), m3);
      }
      float* o0 = dst0 + static_cast<std::size_t>(2 * tx) * kB;
      float* o1 = dst1 + static_cast<std::size_t>(2 * tx) * kB;
      _mm256_store_ps(o0, _mm256_add_ps(_mm256_add_ps(s0[0], s0[1]), s0[2]));
      _mm256_store_ps(o0 + kB, _mm256_sub_ps(_mm256_sub_ps(s0[1], s0[2]), s0[3]));
      _mm256_store_ps(o1, _mm256_add_ps(_mm256_add_ps(s1[0], s1[1]), s1[2]));
      _mm256_store_ps(o1 + kB, _mm256_sub_ps(_mm256_sub_ps(s1[1], s1[2]), s1[3]));
    }
  }
}

// out_b (blocked as b) = the k x k "same" correlation (k = 3, 5, 7) of in_b (blocked as b,
// padded by S = (k - 1) / 2) with value(o, i, ky, kx), o < out_channels, i < in_channels; H
// and W even. band_floats bounds a band's transformed tiles (tests pass small bands to cover
// several).
template <typename F>
void WinogradCore(const Blocked& b, const float* in_b, int out_channels, int in_channels, F&& value, float* out_b,
                  ConvWorkspace* ws, std::size_t band_floats) {
  const int S = SubKernels(b.k), th = b.ho / 2, tw = b.wt / 2, gh = th + S - 1, gw = tw + S - 1;
  // Without a halo (S = 1) the bands run over the tile rows of all images; with one, over each
  // image's.
  const std::int64_t span = S == 1 ? static_cast<std::int64_t>(b.n) * th : th;
  const int images = S == 1 ? 1 : b.n;
  // vb: one band as 16 images (one per product xi) of (rows + S - 1) x gw transformed tiles,
  // S x S taps, image xi with the packed weights of product xi; rows x tw outputs.
  const std::size_t per_row = static_cast<std::size_t>(16) * std::max(b.ib, b.ob) * gw * kB;
  const int band = static_cast<int>(std::clamp<std::int64_t>(static_cast<std::int64_t>(band_floats / per_row), 1, span));
  Blocked vb = b;
  vb.n = 16;
  vb.k = vb.kh = vb.kw = S;
  vb.st = 1;
  vb.oy = vb.ox = vb.pad = 0;
  vb.wp = gw;
  vb.wt = tw;
  const std::size_t pack_floats = vb.weight_block() * vb.ob;
  const std::size_t v_floats = static_cast<std::size_t>(16) * b.ib * (band + S - 1) * gw * kB;
  const std::size_t m_floats = static_cast<std::size_t>(16) * b.ob * band * tw * kB;
  ws->winograd.Resize(16 * pack_floats + v_floats + m_floats);
  float* packed = ws->winograd.data();
  float* v = packed + 16 * pack_floats;
  float* m = v + v_floats;
  WinogradWeights(out_channels, in_channels, vb, value, packed, pack_floats);
  vb.wstride = pack_floats;
  for (int n = 0; n < images; ++n)
    for (std::int64_t t0 = 0; t0 < span; t0 += band) {
      const int rows = static_cast<int>(std::min<std::int64_t>(band, span - t0));
      vb.hp = rows + S - 1;
      vb.ho = rows;
      WinogradInput(b, in_b, gh, gw, n * gh + t0, rows + S - 1, v);
      BlockedCore(vb, v, packed, m);
      WinogradOutput(b, m, n * th + t0, rows, out_b);
    }
}

// For a 3x3, 5x5 or 7x7 stride-1 correlation from conv_in to conv_out channels (the layer's, or
// swapped for dL/din); the bounds measured in layer_passes_benchmark on the 3x3 layers. With
// fewer than 32 channels on either side (upconv1: 32 -> 16 at 512 x 256) the 16 GEMMs are too
// thin to pay for the transforms' memory traffic. The forward and dL/din need >= 32 tiles (the
// 16 x 8 layers at batch 1: 32, where the vectorized weight transform made them 10 to 30 %
// faster than direct); the dW >= 128 (at 32 tiles its 16 (Co x Ci) reductions took 2x the
// direct dW), >= 256 with the wide tiles of AVX-512VL builds (Zen 4, batch 4: the 16 x 8
// layers' 128 tiles, e.g. iconv6's dW 38.9 direct against 43.0 ms Winograd, min of 3
// interleaved runs).
constexpr std::int64_t kWinogradMinTiles = 32;
constexpr std::int64_t kWinogradWeightGradientMinTiles = kTileAccumulators >= 24 ? 256 : 128;
bool WinogradApplies(const Conv2dShape& s, int conv_in, int conv_out, std::int64_t min_tiles = kWinogradMinTiles) {
  const std::int64_t tiles = static_cast<std::int64_t>(s.batch) * (s.in_height / 2) * (s.in_width / 2);
  return (s.kernel == 3 || s.kernel == 5 || s.kernel == 7) && s.stride == 1 && s.in_height % 2 == 0 &&
         s.in_width % 2 == 0 && conv_in >= 32 && conv_out >= 32 && tiles >= min_tiles;
}
bool WinogradWeightGradientApplies(const Conv2dShape& s) {
  return WinogradApplies(s, s.in_channels, s.out_channels, kWinogradWeightGradientMinTiles);
}

std::size_t BandFloats(std::size_t requested) { return requested > 0 ? requested : kWinogradBandFloats; }

// dW tile: NOB output blocks x NI input channels (of one input block, from i0) of one tap,
// over one output row: acc[j][q] (8 output channels) += in_b(s y + ky, s x + kx)[i0 + q] g_b(y, x)
// of block ob0 + j, for every x. NOB x NI accumulators + NOB loaded g vectors + 1 broadcast.
template <int NOB, int NI, int ST>
inline void WeightRow(int wo, const float* in_px, const float* const* g_rows, float* dw_tap) {
  constexpr int P = ST * kB;
  __m256 acc[NOB][NI];
#pragma GCC unroll 3
  for (int j = 0; j < NOB; ++j)
#pragma GCC unroll 8
    for (int q = 0; q < NI; ++q) acc[j][q] = _mm256_load_ps(dw_tap + (q * NOB + j) * kB);
  const float* g0 = g_rows[0];
  const float* g1 = NOB > 1 ? g_rows[1] : g_rows[0];
  const float* g2 = NOB > 2 ? g_rows[2] : g_rows[0];
  for (int x = 0; x < wo; ++x, in_px += P) {
    const __m256 v0 = _mm256_load_ps(g0 + x * kB);
    __m256 v1 = v0, v2 = v0;
    if constexpr (NOB > 1) v1 = _mm256_load_ps(g1 + x * kB);
    if constexpr (NOB > 2) v2 = _mm256_load_ps(g2 + x * kB);
#pragma GCC unroll 8
    for (int q = 0; q < NI; ++q) {
      const __m256 a = _mm256_broadcast_ss(in_px + q);
      acc[0][q] = _mm256_fmadd_ps(a, v0, acc[0][q]);
      if constexpr (NOB > 1) acc[1][q] = _mm256_fmadd_ps(a, v1, acc[1][q]);
      if constexpr (NOB > 2) acc[2][q] = _mm256_fmadd_ps(a, v2, acc[2][q]);
    }
  }
#pragma GCC unroll 3
  for (int j = 0; j < NOB; ++j)
#pragma GCC unroll 8
    for (int q = 0; q < NI; ++q) _mm256_store_ps(dw_tap + (q * NOB + j) * kB, acc[j][q]);
}

// dW_b for one (group of NOB output blocks from ob0, input block ib) item over the output rows
// [r0, r1) of all images (row r = n Ho + y): dw_b[(ob - ob0)][ky][kx][i][o] (the item's own
// scratch, NOB x k x k x 64 floats).
template <int NOB, int ST>
void WeightItem(const Blocked& b, const Blocked& gb, int gpad, const float* in_b, const float* g_b, int ob0, int ib,
                std::int64_t r0, std::int64_t r1, float* dw) {
  constexpr int NI = NOB == 1 || kTileAccumulators >= 24 ? 8 : 4;  // NOB x NI <= kTileAccumulators
  const int k = b.k, ni = b.channels_in(ib);
  const std::size_t plane = static_cast<std::size_t>(b.hp) * b.wp * kB;
  const std::size_t gplane = static_cast<std::size_t>(gb.hp) * gb.wp * kB;
  for (std::int64_t r = r0; r < r1; ++r) {
    const int n = static_cast<int>(r / b.ho), y = static_cast<int>(r % b.ho);
    const float* in_c = in_b + n * b.in_image() + ib * plane;
    const float* g_image = g_b + n * gb.in_image();
    const float* g_rows[3];
    for (int j = 0; j < NOB; ++j)
      g_rows[j] = g_image + (ob0 + j) * gplane + (static_cast<std::size_t>(y + gpad) * gb.wp + gpad) * kB;
    for (int ky = 0; ky < k; ++ky) {
      const float* in_row = in_c + static_cast<std::size_t>(ST * y + ky) * b.wp * kB;
      for (int kx = 0; kx < k; ++kx)
        for (int i0 = 0; i0 < ni; i0 += NI) {
          // dw layout [ky][kx][i][j][o]: a tile's NOB x NI vectors at one pointer.
          float* dw_tap = dw + ((static_cast<std::size_t>(ky) * k + kx) * kB + i0) * NOB * kB;
          WeightRow<NOB, NI, ST>(b.wt, in_row + kx * kB + i0, g_rows, dw_tap);
        }
    }
  }
}

}  // namespace

bool BlockedConvAvailable(const Conv2dShape& s) { return s.kernel % 2 == 1; }

bool BlockedConvUsesWinograd(const Conv2dShape& s, bool input_gradient) {
  return input_gradient ? WinogradApplies(s, s.out_channels, s.in_channels)
                        : WinogradApplies(s, s.in_channels, s.out_channels);
}

void BlockedConvForward(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                        ConvWorkspace* ws, std::size_t winograd_band_floats) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels, H = s.in_height, W = s.in_width;
  const Blocked b = MakeBlocked(s.batch, Ci, Co, H, W, k, s.stride);
  ws->columns.Resize(b.in_image() * b.n);
  ws->packed.Resize(b.weight_block() * b.ob);
  ws->staging.Resize(b.out_image() * b.n);
  ToBlocked(in, Ci, H, W, b, ws->columns.data());
  auto value = [&](int o, int i, int ky, int kx) { return weight[((static_cast<std::size_t>(o) * Ci + i) * k + ky) * k + kx]; };
  if (WinogradApplies(s, Ci, Co)) {
    WinogradCore(b, ws->columns.data(), Co, Ci, value, ws->staging.data(), ws, BandFloats(winograd_band_floats));
  } else {
    PackWeights(Co, Ci, b, value, ws->packed.data());
    BlockedCore(b, ws->columns.data(), ws->packed.data(), ws->staging.data());
  }
  FromBlocked(ws->staging.data(), b, Co, b.ho, b.wt, bias, false, out, s.activation,
              static_cast<float>(s.activation_scale));
}

namespace {

// dweight += the blocked dW of in_b (blocked as b) and g_b (blocked as gb, its rows and
// columns offset by gpad); scratch holds the per-item partial blocks.
void WeightGradientCore(const Conv2dShape& s, const Blocked& b, const float* in_b, const Blocked& gb, int gpad,
                        const float* g_b, float* dweight, AlignedBuffer<float>* scratch) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels;
  struct Item {
    int ob0, nob, ib;
  };
  std::vector<Item> items;
  for (int ib = 0; ib < b.ib; ++ib) {
    int ob = 0;
    for (; ob + 3 <= b.ob; ob += 3) items.push_back({ob, 3, ib});
    for (; ob + 2 <= b.ob; ob += 2) items.push_back({ob, 2, ib});
    for (; ob < b.ob; ++ob) items.push_back({ob, 1, ib});
  }
  const std::size_t tap_floats = static_cast<std::size_t>(k) * k * kB * kB;  // per (ob, ib)
  const std::int64_t count = static_cast<std::int64_t>(items.size()), rows = static_cast<std::int64_t>(b.n) * b.ho;
  // Few items (few channels, e.g. 18 -> 16) would leave a thread idle: each item's rows are then
  // split into parts with their own scratch, summed in part order below. The split does not
  // depend on the thread count, so neither does the sum.
  constexpr std::int64_t kMinUnits = 16;
  const std::int64_t parts = std::clamp<std::int64_t>((kMinUnits + count - 1) / count, 1, rows);
  const std::size_t part_floats = tap_floats * b.ob * b.ib;
  scratch->Resize(part_floats * parts);
  float* dw_b = scratch->data();
  const std::int64_t units = count * parts;
#pragma omp parallel
  {
    // Fixed contiguous shares of the (item, part) units, each owning its dW scratch: the result
    // does not depend on the thread count's timing.
    const int nth = omp_get_num_threads(), id = omp_get_thread_num();
    for (std::int64_t u = units * id / nth; u < units * (id + 1) / nth; ++u) {
      const Item& it = items[u / parts];
      const std::int64_t q = u % parts, r0 = rows * q / parts, r1 = rows * (q + 1) / parts;
      float* dw = dw_b + q * part_floats + (static_cast<std::size_t>(it.ib) * b.ob + it.ob0) * tap_floats;
      std::memset(dw, 0, sizeof(float) * tap_floats * it.nob);
      const bool s1 = b.st == 1;
      if (it.nob == 3) {
        s1 ? WeightItem<3, 1>(b, gb, gpad, in_b, g_b, it.ob0, it.ib, r0, r1, dw)
           : WeightItem<3, 2>(b, gb, gpad, in_b, g_b, it.ob0, it.ib, r0, r1, dw);
      } else if (it.nob == 2) {
        s1 ? WeightItem<2, 1>(b, gb, gpad, in_b, g_b, it.ob0, it.ib, r0, r1, dw)
           : WeightItem<2, 2>(b, gb, gpad, in_b, g_b, it.ob0, it.ib, r0, r1, dw);
      } else {
        s1 ? WeightItem<1, 1>(b, gb, gpad, in_b, g_b, it.ob0, it.ib, r0, r1, dw)
           : WeightItem<1, 2>(b, gb, gpad, in_b, g_b, it.ob0, it.ib, r0, r1, dw);
      }
    }
  }
  // dweight (Co, Ci, k, k) += the parts of dw_b: item (ob0, nob, ib) holds [ky][kx][i][j][o]
  // for ob0 + j.
#pragma omp parallel for schedule(static)
  for (std::int64_t t = 0; t < count; ++t) {
    const Item& it = items[t];
    const float* dw = dw_b + (static_cast<std::size_t>(it.ib) * b.ob + it.ob0) * tap_floats;
    // Per output channel, the item's (i, ky, kx) entries are one contiguous run of dweight: the
    // scattered reads stay in the item's L1-sized scratch.
    const int ni = b.channels_in(it.ib);
    for (int j = 0; j < it.nob; ++j)
      for (int o = 0; o < kB; ++o) {
        const int oc = (it.ob0 + j) * kB + o;
        if (oc >= Co) break;
        float* dst = dweight + (static_cast<std::size_t>(oc) * Ci + it.ib * kB) * k * k;
        for (int i = 0; i < ni; ++i)
          for (int t2 = 0; t2 < k * k; ++t2) {
            const std::size_t at = ((static_cast<std::size_t>(t2) * kB + i) * it.nob + j) * kB + o;
            float sum = 0.0f;
            for (std::int64_t q = 0; q < parts; ++q) sum += dw[q * part_floats + at];
            dst[i * k * k + t2] += sum;
          }
      }
  }
}

// dW by Winograd F(3x3, 2x2): per 2x2 tile of g, its contribution to the 3x3 dW is
// A^T [(G g G^T) . (B^T d B)] A with the forward's input transform B^T d B of the 4x4 input
// tile (so V is WinogradInput's), G = [1 0; .5 .5; .5 -.5; 0 -1] (its last row negated to
// match that B^T's last row [0 1 0 -1]) and A^T = [1 1 1 0; 0 1 -1 0; 0 1 1 1]. The sums over
// tiles are 16 channel GEMMs M_xi (Co x Ci) += Gt_xi^T V_xi, run by WeightGradientCore with
// 1x1 taps; dweight += A^T M A once at the end.

// Tile rows [r0, r0 + rows) of g_b (blocked as gb, read at the offset gpad) -> gt, 16 planes
// of (ob, rows, W/2, 8): G g G^T of each 2x2 tile.
void WinogradGradientTiles(const Blocked& gb, int gpad, int th, int tw, const float* g_b, std::int64_t r0, int rows,
                           float* gt) {
  const int blocks = gb.ib;
  const std::size_t plane = static_cast<std::size_t>(gb.hp) * gb.wp * kB;
  const std::size_t xi_stride = static_cast<std::size_t>(blocks) * rows * tw * kB;
  const __m256 half = _mm256_set1_ps(0.5f);
#pragma omp parallel for schedule(static)
  for (std::int64_t u = 0; u < static_cast<std::int64_t>(rows) * blocks; ++u) {
    const int cb = static_cast<int>(u / rows), rr = static_cast<int>(u % rows);
    const std::int64_t r = r0 + rr;
    const int n = static_cast<int>(r / th), ty = static_cast<int>(r % th);
    const float* src =
        g_b + n * gb.in_image() + cb * plane + (static_cast<std::size_t>(2 * ty + gpad) * gb.wp + gpad) * kB;
    float* dst = gt + (static_cast<std::size_t>(cb) * rows + rr) * tw * kB;
    for (int tx = 0; tx < tw; ++tx) {
      const float* at = src + static_cast<std::size_t>(2 * tx) * kB;
      const __m256 g00 = _mm256_load_ps(at), g01 = _mm256_load_ps(at + kB);
      const __m256 g10 = _mm256_load_ps(at + gb.wp * kB), g11 = _mm256_load_ps(at + gb.wp * kB + kB);
      // G g: rows g0, (g0 + g1) / 2, (g0 - g1) / 2, -g1, each a pair (x0, x1).
      const __m256 t[4][2] = {{g00, g01},
                              {_mm256_mul_ps(half, _mm256_add_ps(g00, g10)), _mm256_mul_ps(half, _mm256_add_ps(g01, g11))},
                              {_mm256_mul_ps(half, _mm256_sub_ps(g00, g10)), _mm256_mul_ps(half, _mm256_sub_ps(g01, g11))},
                              {_mm256_sub_ps(_mm256_setzero_ps(), g10), _mm256_sub_ps(_mm256_setzero_ps(), g11)}};
      float* o = dst + static_cast<std::size_t>(tx) * kB;
#pragma GCC unroll 4
      for (int a = 0; a < 4; ++a) {
        _mm256_store_ps(o + (4 * a + 0) * xi_stride, t[a][0]);
        _mm256_store_ps(o + (4 * a + 1) * xi_stride, _mm256_mul_ps(half, _mm256_add_ps(t[a][0], t[a][1])));
        _mm256_store_ps(o + (4 * a + 2) * xi_stride, _mm256_mul_ps(half, _mm256_sub_ps(t[a][0], t[a][1])));
        _mm256_store_ps(o + (4 * a + 3) * xi_stride, _mm256_sub_ps(_mm256_setzero_ps(), t[a][1]));
      }
    }
  }
}

// dweight (Co, Ci, k, k) += the k x k stride-1 dW (k = 3, 5, 7) of in_b (blocked as b, padded
// by S) and g_b (blocked as gb, offset gpad); H and W even. With S x S sub-kernels (the
// forward's split) each GEMM is an S x S-tap dW over the tile grid: M_xi(o, i, a, c) += sum over
// tiles t of Gt_xi(o, t) V_xi(i, t + (a, c)), and each sub-kernel's 3 x 3 A^T M A adds to the
// taps it owns.
void WinogradWeightGradient(const Conv2dShape& s, const Blocked& b, const float* in_b, const Blocked& gb, int gpad,
                            const float* g_b, float* dweight, ConvWorkspace* ws, std::size_t band_floats) {
  const int Ci = s.in_channels, Co = s.out_channels, k = s.kernel, S = SubKernels(k);
  const int th = b.ho / 2, tw = b.wt / 2, gh = th + S - 1, gw = tw + S - 1;
  const std::int64_t span = S == 1 ? static_cast<std::int64_t>(b.n) * th : th;
  const int images = S == 1 ? 1 : b.n;
  // Each GEMM reads one product's planes only, so a band may hold 16 x band_floats: one
  // product's tiles stay within band_floats. Fewer bands, fewer passes over M's Co x Ci.
  const std::size_t per_row = (static_cast<std::size_t>(b.ib) * gw + static_cast<std::size_t>(b.ob) * tw) * kB;
  const int band = static_cast<int>(std::clamp<std::int64_t>(static_cast<std::int64_t>(band_floats / per_row), 1, span));
  const std::size_t v_floats = static_cast<std::size_t>(16) * b.ib * (band + S - 1) * gw * kB;
  const std::size_t gt_floats = static_cast<std::size_t>(16) * b.ob * band * tw * kB;
  const std::size_t m_floats = static_cast<std::size_t>(Co) * Ci * S * S;
  ws->winograd.Resize(v_floats + gt_floats + 16 * m_floats);
  float* v = ws->winograd.data();
  float* gt = v + v_floats;
  float* m = gt + gt_floats;
  std::memset(m, 0, sizeof(float) * 16 * m_floats);
  Conv2dShape ss = s;
  ss.kernel = S;
  for (int n = 0; n < images; ++n)
    for (std::int64_t t0 = 0; t0 < span; t0 += band) {
      const int rows = static_cast<int>(std::min<std::int64_t>(band, span - t0));
      const std::size_t v_xi = static_cast<std::size_t>(b.ib) * (rows + S - 1) * gw * kB;  // one product's planes
      const std::size_t gt_xi = static_cast<std::size_t>(b.ob) * rows * tw * kB;
      WinogradInput(b, in_b, gh, gw, n * gh + t0, rows + S - 1, v);
      WinogradGradientTiles(gb, gpad, th, tw, g_b, n * th + t0, rows, gt);
      // One product xi: V_xi as one image of (rows + S - 1) x gw tiles (Ci blocks), Gt_xi of
      // rows x tw (Co blocks), S x S taps.
      Blocked vb = b;
      vb.n = 1;
      vb.k = vb.kh = vb.kw = S;
      vb.st = 1;
      vb.oy = vb.ox = vb.pad = 0;
      vb.hp = rows + S - 1;
      vb.wp = gw;
      vb.ho = rows;
      vb.wt = tw;
      Blocked gv = vb;
      gv.ib = b.ob;
      gv.hp = rows;
      gv.wp = tw;
      for (int xi = 0; xi < 16; ++xi)
        WeightGradientCore(ss, vb, v + xi * v_xi, gv, 0, gt + xi * gt_xi, m + xi * m_floats, &ws->packed);
    }
#pragma omp parallel for schedule(static)
  for (int o = 0; o < Co; ++o)
    for (int i = 0; i < Ci; ++i)
      for (int sa = 0; sa < S; ++sa)
        for (int sb = 0; sb < S; ++sb) {
          const std::size_t at = ((static_cast<std::size_t>(o) * Ci + i) * S + sa) * S + sb;
          float x[4][4], t[3][4];
          for (int xi = 0; xi < 16; ++xi) x[xi / 4][xi % 4] = m[xi * m_floats + at];
          for (int c = 0; c < 4; ++c) {
            t[0][c] = x[0][c] + x[1][c] + x[2][c];
            t[1][c] = x[1][c] - x[2][c];
            t[2][c] = x[1][c] + x[2][c] + x[3][c];
          }
          float* dst = dweight + (static_cast<std::size_t>(o) * Ci + i) * k * k;
          for (int ky = 0; ky < 3; ++ky) {
            const float row[3] = {t[ky][0] + t[ky][1] + t[ky][2], t[ky][1] - t[ky][2], t[ky][1] + t[ky][2] + t[ky][3]};
            if (ky == 0 && sa > 0) continue;  // tap 2 sa belongs to sub-kernel sa - 1
            for (int kx = 0; kx < 3; ++kx)
              if (kx > 0 || sb == 0) dst[(2 * sa + ky) * k + 2 * sb + kx] += row[kx];
          }
        }
}

// din (+)= conv(g_b, W~) for a g_b blocked as gb (Co input blocks, padded by p).
void InputGradientCore(const Conv2dShape& s, const Blocked& gb, const float* g_b, const float* weight, float* din,
                       bool accumulate, ConvWorkspace* ws, std::size_t winograd_band_floats) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels;
  ws->gradient.Resize(gb.out_image() * gb.n);
  auto value = [&](int i, int o, int ky, int kx) {
    return weight[((static_cast<std::size_t>(o) * Ci + i) * k + (k - 1 - ky)) * k + (k - 1 - kx)];
  };
  if (WinogradApplies(s, Co, Ci)) {
    WinogradCore(gb, g_b, Ci, Co, value, ws->gradient.data(), ws, BandFloats(winograd_band_floats));
  } else {
    ws->packed.Resize(gb.weight_block() * gb.ob);
    PackWeights(Ci, Co, gb, value, ws->packed.data());
    BlockedCore(gb, g_b, ws->packed.data(), ws->gradient.data());
  }
  FromBlocked(ws->gradient.data(), gb, Ci, s.in_height, s.in_width, nullptr, accumulate, din);
}

}  // namespace

void BlockedConvWeightGradient(const Conv2dShape& s, const float* in, const float* g, float* dweight,
                               ConvWorkspace* ws) {
  const Blocked b = MakeBlocked(s.batch, s.in_channels, s.out_channels, s.in_height, s.in_width, s.kernel, s.stride);
  const Blocked gb = MakeBlocked(s.batch, s.out_channels, s.out_channels, b.ho, b.wt, 1, 1);  // g, no padding
  ws->columns.Resize(b.in_image() * b.n);
  ws->staging.Resize(gb.in_image() * gb.n);
  ToBlocked(in, s.in_channels, s.in_height, s.in_width, b, ws->columns.data());
  ToBlocked(g, s.out_channels, b.ho, b.wt, gb, ws->staging.data());
  if (WinogradWeightGradientApplies(s))
    WinogradWeightGradient(s, b, ws->columns.data(), gb, 0, ws->staging.data(), dweight, ws, kWinogradBandFloats);
  else
    WeightGradientCore(s, b, ws->columns.data(), gb, 0, ws->staging.data(), dweight, &ws->packed);
}

void BlockedConvInputGradient(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                              ConvWorkspace* ws, std::size_t winograd_band_floats) {
  // din = conv(g, W~): Co -> Ci channels, the taps mirrored (stride 1 only).
  const Blocked gb = MakeBlocked(s.batch, s.out_channels, s.in_channels, s.in_height, s.in_width, s.kernel, 1);
  ws->staging.Resize(gb.in_image() * gb.n);
  ToBlocked(g, s.out_channels, s.in_height, s.in_width, gb, ws->staging.data());
  InputGradientCore(s, gb, ws->staging.data(), weight, din, accumulate, ws, winograd_band_floats);
}

void BlockedConvInputGradientStride2(const Conv2dShape& s, const float* weight, const float* g, float* din,
                                     bool accumulate, ConvWorkspace* ws) {
  const int k = s.kernel, p = (k - 1) / 2, Ci = s.in_channels, Co = s.out_channels;
  const int H = s.in_height, W = s.in_width, Ho = s.out_height(), Wo = s.out_width();
  // g padded by p: every phase offset |(r + p - k') / 2| <= (p + 1) / 2 <= p.
  const Blocked gb = MakeBlocked(s.batch, Co, Ci, Ho, Wo, k, 1);
  ws->staging.Resize(gb.in_image() * gb.n);
  ToBlocked(g, Co, Ho, Wo, gb, ws->staging.data());
  for (int r = 0; r < 4; ++r) {
    const int ry = r / 2, rx = r % 2;
    // Phase (ry, rx): din(2a + ry, 2b + rx) = sum over ky = ry + p (mod 2), kx = rx + p (mod 2)
    // of W(o, i, ky, kx) g(o, a + (ry + p - ky) / 2, b + (rx + p - kx) / 2): a stride-1
    // correlation of g with the sub-kernel, taps in ascending offset (descending k).
    int ky_of[kernels::kMaxTapSide], kx_of[kernels::kMaxTapSide], nty = 0, ntx = 0;
    for (int t = k - 1; t >= 0; --t) {
      if (((ry + p - t) & 1) == 0) ky_of[nty++] = t;
      if (((rx + p - t) & 1) == 0) kx_of[ntx++] = t;
    }
    const int hph = (H - ry + 1) / 2, wph = (W - rx + 1) / 2;
    if (hph <= 0 || wph <= 0) continue;
    // Phase rows (n, input block, a), the block's channels innermost: a blocked row is read
    // from L1 by its 8 channels.
    const int iblocks = Blocks(Ci);
    auto each_pixel = [&](auto&& f) {
#pragma omp parallel for schedule(static)
      for (std::int64_t row = 0; row < static_cast<std::int64_t>(s.batch) * iblocks * hph; ++row) {
        const int a = static_cast<int>(row % hph), ibk = static_cast<int>((row / hph) % iblocks);
        const int n = static_cast<int>(row / (static_cast<std::int64_t>(hph) * iblocks));
        for (int i = ibk * kB; i < std::min(Ci, (ibk + 1) * kB); ++i)
          f(n, i, a, din + ((static_cast<std::size_t>(n) * Ci + i) * H + 2 * a + ry) * W + rx);
      }
    };
    if (nty == 0 || ntx == 0) {  // no tap reaches this phase (k = 1)
      if (!accumulate)
        each_pixel([&](int, int, int, float* dst) {
          for (int b = 0; b < wph; ++b) dst[2 * b] = 0.0f;
        });
      continue;
    }
    Blocked bp = gb;
    bp.kh = nty;
    bp.kw = ntx;
    bp.ho = hph;
    bp.wt = wph;
    bp.oy = p + (ry + p - ky_of[0]) / 2;
    bp.ox = p + (rx + p - kx_of[0]) / 2;
    ws->packed.Resize(bp.weight_block() * bp.ob);
    ws->gradient.Resize(bp.out_image() * bp.n);
    PackWeights(Ci, Co, bp,
                [&](int i, int o, int t, int u) {
                  return weight[((static_cast<std::size_t>(o) * Ci + i) * k + ky_of[t]) * k + kx_of[u]];
                },
                ws->packed.data());
    BlockedCore(bp, ws->staging.data(), ws->packed.data(), ws->gradient.data());
    const float* out_b = ws->gradient.data();
    each_pixel([&](int n, int i, int a, float* dst) {
      const float* src = out_b + n * bp.out_image() + ((static_cast<std::size_t>(i / kB) * bp.ho + a) * bp.wt) * kB + i % kB;
      if (accumulate) {
        for (int b = 0; b < wph; ++b) dst[2 * b] += src[static_cast<std::size_t>(b) * kB];
      } else {
        for (int b = 0; b < wph; ++b) dst[2 * b] = src[static_cast<std::size_t>(b) * kB];
      }
    });
  }
}

void BlockedConvBackward(const Conv2dShape& s, const float* in, const float* weight, const float* g, float* din,
                         bool accumulate, float* dweight, ConvWorkspace* ws, std::size_t winograd_band_floats) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels, H = s.in_height, W = s.in_width;
  // g blocked once, padded for dL/din's taps; dW reads it at the offset p.
  const Blocked gb = MakeBlocked(s.batch, Co, Ci, H, W, k, 1);
  const Blocked b = MakeBlocked(s.batch, Ci, Co, H, W, k, 1);
  ws->columns.Resize(b.in_image() * b.n);
  ws->staging.Resize(gb.in_image() * gb.n);
  ToBlocked(in, Ci, H, W, b, ws->columns.data());
  ToBlocked(g, Co, H, W, gb, ws->staging.data());
  if (WinogradWeightGradientApplies(s))
    WinogradWeightGradient(s, b, ws->columns.data(), gb, (k - 1) / 2, ws->staging.data(), dweight, ws,
                           BandFloats(winograd_band_floats));
  else
    WeightGradientCore(s, b, ws->columns.data(), gb, (k - 1) / 2, ws->staging.data(), dweight, &ws->packed);
  InputGradientCore(s, gb, ws->staging.data(), weight, din, accumulate, ws, winograd_band_floats);
}

// The 3x3 "same" convolution of u = nearest_x2(x), x (N, Ci, h, w), without u: output
// (2 y + dy, 2 x + dx) reads u rows 2 y + dy + ky - 1, i.e. x rows y + floor((dy + ky - 1) / 2),
// two distinct rows per parity dy. So each output parity (dy, dx) is a 2 x 2 correlation of x
// (padded by 1, taps at offset (dy, dx)) with summed weights
//   W_p(o, i, ty, tx) = sum of W(o, i, ky, kx) over PhaseTap(dy, ky) = ty, PhaseTap(dx, kx) = tx,
// 16 multiplies per 2 x 2 outputs instead of 36, on a quarter of the pixels.
namespace {

int PhaseTap(int d, int k) { return (d + k + 1) / 2 - d; }

// W_p of parity p = 2 dy + dx for weight (Co, Ci, 3, 3).
float PhaseWeight(const float* weight, int Ci, int p, int o, int i, int ty, int tx) {
  const int dy = p / 2, dx = p % 2;
  const float* w = weight + (static_cast<std::size_t>(o) * Ci + i) * 9;
  float sum = 0.0f;
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx)
      if (PhaseTap(dy, ky) == ty && PhaseTap(dx, kx) == tx) sum += w[ky * 3 + kx];
  return sum;
}

// The x blocked with padding 1, and the 2 x 2 problem (ho = h, wt = w) of every parity.
Blocked UpsampledBlocked(const Conv2dShape& s) {
  Blocked b = MakeBlocked(s.batch, s.in_channels, s.out_channels, s.in_height / 2, s.in_width / 2, 3, 1);
  b.k = b.kh = b.kw = 2;
  return b;
}

// out (N, Co, 2h, 2w) from the 4 parities' blocked outputs (p = 2 dy + dx, each blocked as b,
// p_floats apart) + bias, then act on each row while it is in L1.
void FromParities(const float* out_b, std::size_t p_floats, const Blocked& b, int channels, const float* bias,
                  float* out, Activation act, float act_scale) {
  const int blocks = Blocks(channels), H = 2 * b.ho, W = 2 * b.wt;
  const std::int64_t rows = static_cast<std::int64_t>(b.n) * blocks * H;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int Y = static_cast<int>(r % H), cb = static_cast<int>((r / H) % blocks);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(H) * blocks));
    const float* row0 = out_b + 2 * (Y % 2) * p_floats + n * b.out_image() +
                        ((static_cast<std::size_t>(cb) * b.ho + Y / 2) * b.wt) * kB;
    const float* row1 = row0 + p_floats;
    for (int c = 0; c < kB; ++c) {
      const int ch = cb * kB + c;
      if (ch >= channels) break;
      float* dst = out + ((static_cast<std::size_t>(n) * channels + ch) * H + Y) * W;
      const float bv = bias != nullptr ? bias[ch] : 0.0f;
      for (int x = 0; x < b.wt; ++x) {
        dst[2 * x] = row0[static_cast<std::size_t>(x) * kB + c] + bv;
        dst[2 * x + 1] = row1[static_cast<std::size_t>(x) * kB + c] + bv;
      }
      if (act != Activation::kIdentity) ActivationForward<float>(act, dst, dst, W, act_scale);
    }
  }
}

// g (N, Co, 2h, 2w) -> gs (blocked as gs: N, 4 gob, h + 2, w + 2, 8), block p gob + cb holding
// parity p's g(o, 2 y + dy, 2 x + dx) at row y + 1 + dy, column x + 1 + dx (zero elsewhere):
// dL/dx then reads every parity at one offset (1, 1).
void ToBlockedParities(const float* g, int channels, const Blocked& gs, int gob, float* gs_b) {
  const int h = gs.ho, w = gs.wt, H = 2 * h, W = 2 * w;
  const std::int64_t rows = static_cast<std::int64_t>(gs.n) * gs.ib * gs.hp;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int R = static_cast<int>(r % gs.hp), sb = static_cast<int>((r / gs.hp) % gs.ib);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(gs.hp) * gs.ib));
    const int p = sb / gob, cb = sb % gob, dy = p / 2, dx = p % 2;
    float* dst = gs_b + static_cast<std::size_t>(r) * gs.wp * kB;
    std::memset(dst, 0, sizeof(float) * gs.wp * kB);
    const int y = R - 1 - dy;
    if (y < 0 || y >= h) continue;
    for (int c = 0; c < kB; ++c) {
      const int ch = cb * kB + c;
      if (ch >= channels) break;
      const float* src = g + ((static_cast<std::size_t>(n) * channels + ch) * H + 2 * y + dy) * W + dx;
      float* d = dst + static_cast<std::size_t>(1 + dx) * kB + c;
      for (int x = 0; x < w; ++x) d[static_cast<std::size_t>(x) * kB] = src[2 * x];
    }
  }
}

}  // namespace

bool BlockedUpsampledConvAvailable(const Conv2dShape& s) {
  return s.kernel == 3 && s.stride == 1 && s.in_height % 2 == 0 && s.in_width % 2 == 0;
}

void BlockedUpsampledConvForward(const Conv2dShape& s, const float* x, const float* weight, const float* bias,
                                 float* out, ConvWorkspace* ws) {
  const int Ci = s.in_channels, Co = s.out_channels;
  const Blocked b = UpsampledBlocked(s);
  const std::size_t w_floats = b.weight_block() * b.ob, p_floats = b.out_image() * b.n;
  ws->columns.Resize(b.in_image() * b.n);
  ws->packed.Resize(4 * w_floats);
  ws->staging.Resize(4 * p_floats);
  ToBlocked(x, Ci, b.ho, b.wt, b, ws->columns.data());
  for (int p = 0; p < 4; ++p) {
    Blocked bp = b;
    bp.oy = p / 2;
    bp.ox = p % 2;
    float* packed = ws->packed.data() + p * w_floats;
    PackWeights(Co, Ci, bp, [&](int o, int i, int ty, int tx) { return PhaseWeight(weight, Ci, p, o, i, ty, tx); },
                packed);
    BlockedCore(bp, ws->columns.data(), packed, ws->staging.data() + p * p_floats);
  }
  FromParities(ws->staging.data(), p_floats, b, Co, bias, out, s.activation, static_cast<float>(s.activation_scale));
}

void BlockedUpsampledConvBackward(const Conv2dShape& s, const float* x, const float* weight, const float* g,
                                  float* dx, bool accumulate, float* dweight, ConvWorkspace* ws) {
  const int Ci = s.in_channels, Co = s.out_channels, gob = Blocks(Co);
  const Blocked b = UpsampledBlocked(s);
  // The parities of g stacked as 4 gob input blocks of dL/dx's 2 x 2 correlation (Ci outputs).
  Blocked gs = MakeBlocked(s.batch, 4 * gob * kB, Ci, b.ho, b.wt, 3, 1);
  gs.k = gs.kh = gs.kw = 2;
  gs.oy = gs.ox = 1;
  ws->columns.Resize(b.in_image() * b.n);
  ws->staging.Resize(gs.in_image() * gs.n);
  ToBlocked(x, Ci, b.ho, b.wt, b, ws->columns.data());
  ToBlockedParities(g, Co, gs, gob, ws->staging.data());
  // dW_p(o, i, ty, tx) = sum over y, x of g_p(o, y, x) x(i, y + dy + ty - 1, x + dx + tx - 1): the
  // blocked dW of each parity, then dW(o, i, ky, kx) += dW_p(o, i, PhaseTap(dy, ky), PhaseTap(dx, kx)) over p.
  const std::size_t wp_floats = static_cast<std::size_t>(Co) * Ci * 4;
  ws->winograd.Resize(4 * wp_floats);
  float* dwp = ws->winograd.data();
  std::memset(dwp, 0, sizeof(float) * 4 * wp_floats);
  Conv2dShape s2 = s;
  s2.kernel = 2;
  const std::size_t gplane = static_cast<std::size_t>(gs.hp) * gs.wp * kB;
  for (int p = 0; p < 4; ++p) {
    // Both read from the parity's origin (dy, dx): x rows y + dy + ty, g's stacked row y + 1 + dy.
    const float* xp = ws->columns.data() + (static_cast<std::size_t>(p / 2) * b.wp + p % 2) * kB;
    const float* gp = ws->staging.data() + p * gob * gplane + (static_cast<std::size_t>(p / 2) * gs.wp + p % 2) * kB;
    WeightGradientCore(s2, b, xp, gs, 1, gp, dwp + p * wp_floats, &ws->packed);
  }
#pragma omp parallel for schedule(static)
  for (int o = 0; o < Co; ++o)
    for (int i = 0; i < Ci; ++i) {
      const std::size_t at = static_cast<std::size_t>(o) * Ci + i;
      for (int p = 0; p < 4; ++p)
        for (int ky = 0; ky < 3; ++ky)
          for (int kx = 0; kx < 3; ++kx)
            dweight[at * 9 + ky * 3 + kx] += dwp[p * wp_floats + at * 4 + PhaseTap(p / 2, ky) * 2 + PhaseTap(p % 2, kx)];
    }
  if (dx == nullptr) return;
  // dx(i, r, c) = sum over p, o and (t, u) of W_p(o, i, 1 - t, 1 - u) gs(p, o, r + 1 + t, c + 1 + u).
  ws->packed.Resize(gs.weight_block() * gs.ob);
  PackWeights(Ci, 4 * gob * kB, gs,
              [&](int i, int sc, int t, int u) {
                const int p = sc / (gob * kB), o = sc % (gob * kB);
                return o < Co ? PhaseWeight(weight, Ci, p, o, i, 1 - t, 1 - u) : 0.0f;
              },
              ws->packed.data());
  ws->gradient.Resize(gs.out_image() * gs.n);
  BlockedCore(gs, ws->staging.data(), ws->packed.data(), ws->gradient.data());
  FromBlocked(ws->gradient.data(), gs, Ci, b.ho, b.wt, nullptr, accumulate, dx);
}

#else  // no AVX2

bool BlockedConvAvailable(const Conv2dShape&) { return false; }
bool BlockedConvUsesWinograd(const Conv2dShape&, bool) { return false; }
void BlockedConvForward(const Conv2dShape&, const float*, const float*, const float*, float*, ConvWorkspace*,
                        std::size_t) {}
void BlockedConvInputGradient(const Conv2dShape&, const float*, const float*, float*, bool, ConvWorkspace*,
                              std::size_t) {}
void BlockedConvWeightGradient(const Conv2dShape&, const float*, const float*, float*, ConvWorkspace*) {}
void BlockedConvBackward(const Conv2dShape&, const float*, const float*, const float*, float*, bool, float*,
                         ConvWorkspace*, std::size_t) {}
void BlockedConvInputGradientStride2(const Conv2dShape&, const float*, const float*, float*, bool, ConvWorkspace*) {}
bool BlockedUpsampledConvAvailable(const Conv2dShape&) { return false; }
void BlockedUpsampledConvForward(const Conv2dShape&, const float*, const float*, const float*, float*,
                                 ConvWorkspace*) {}
void BlockedUpsampledConvBackward(const Conv2dShape&, const float*, const float*, const float*, float*, bool, float*,
                                  ConvWorkspace*) {}

#endif

}  // namespace zdepth::nn
