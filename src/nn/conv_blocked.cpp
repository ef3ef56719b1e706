#include "src/nn/conv_blocked.h"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace zdepth::nn {

#if defined(__AVX2__) && defined(__FMA__)

namespace {

constexpr int kB = 8;       // channels per block = AVX2 lanes
constexpr int kWidthStep = 12;  // output rows are padded to a multiple of every tile's UR

int Blocks(int channels) { return (channels + kB - 1) / kB; }

// The blocked problem: in_b (N, ib, Hp, Wp, 8) -> out_b (N, ob, Ho, Wt, 8), k x k taps.
struct Blocked {
  int n, ib, ob, ho, wt, k, hp, wp;
  std::size_t in_image() const { return static_cast<std::size_t>(ib) * hp * wp * kB; }
  std::size_t out_image() const { return static_cast<std::size_t>(ob) * ho * wt * kB; }
  std::size_t weight_block() const { return static_cast<std::size_t>(ib) * k * k * kB * kB; }  // one ob
};

Blocked MakeBlocked(int batch, int in_channels, int out_channels, int height, int width, int k) {
  Blocked b;
  b.n = batch;
  b.ib = Blocks(in_channels);
  b.ob = Blocks(out_channels);
  b.ho = height;
  b.wt = (width + kWidthStep - 1) / kWidthStep * kWidthStep;
  b.k = k;
  b.hp = height + k - 1;
  b.wp = b.wt + k - 1;
  return b;
}

// in (N, C, H, W) NCHW -> in_b with p = (k-1)/2 zero rows/columns around (and zero channels
// past C, zero columns past W).
void ToBlocked(const float* in, int channels, int height, int width, const Blocked& b, float* in_b) {
  const int p = (b.k - 1) / 2;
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
// immediate offsets reach a tile's weight vectors.
template <typename F>
void PackWeights(int out_channels, int in_channels, const Blocked& b, F&& value, float* w_b) {
  const int k = b.k;
#pragma omp parallel for schedule(static)
  for (int ob = 0; ob < b.ob; ++ob) {
    int ob0, nb;
    GroupOf(ob, b.ob, &ob0, &nb);
    for (int ib = 0; ib < b.ib; ++ib)
      for (int ky = 0; ky < k; ++ky)
        for (int kx = 0; kx < k; ++kx) {
          float* dst = w_b + ob0 * b.weight_block() +
                       ((static_cast<std::size_t>(ib) * k + ky) * k + kx) * kB * nb * kB + (ob - ob0) * kB;
          for (int i = 0; i < kB; ++i)
            for (int o = 0; o < kB; ++o) {
              const int oc = ob * kB + o, ic = ib * kB + i;
              dst[i * nb * kB + o] = (oc < out_channels && ic < in_channels) ? value(oc, ic, ky, kx) : 0.0f;
            }
        }
  }
}

// One tile: UR pixels (x0 ..) of row y, NB output blocks (ob0 ..), the whole reduction.
template <int NB, int UR>
inline void Tile(const Blocked& b, const float* in_image, const float* w_b, int ob0, int y, int x0, float* out_image) {
  __m256 acc[NB][UR];
#pragma GCC unroll 4
  for (int ii = 0; ii < NB; ++ii)
#pragma GCC unroll 12
    for (int jj = 0; jj < UR; ++jj) acc[ii][jj] = _mm256_setzero_ps();
  const std::size_t wblock = b.weight_block();
  const std::size_t plane = static_cast<std::size_t>(b.hp) * b.wp * kB;
  const int k = b.k;
  for (int ib = 0; ib < b.ib; ++ib) {
    const float* ip_c = in_image + ib * plane;
    const float* wp_c = w_b + static_cast<std::size_t>(ob0) * wblock + static_cast<std::size_t>(ib) * k * k * kB * NB * kB;
    for (int ky = 0; ky < k; ++ky) {
      const float* ip_row = ip_c + (static_cast<std::size_t>(y + ky) * b.wp + x0) * kB;
      const float* wp_row = wp_c + static_cast<std::size_t>(ky) * k * kB * NB * kB;
      for (int kx = 0; kx < k; ++kx) {
        const float* ip = ip_row + kx * kB;
        const float* wp = wp_row + kx * kB * NB * kB;
#pragma GCC unroll 2
        for (int i = 0; i < kB; ++i) {
          if constexpr (UR == 3) {
            // 3 broadcast pixels + 1 weight vector at a time + 12 accumulators = 16 registers.
            const __m256 v0 = _mm256_broadcast_ss(ip + i), v1 = _mm256_broadcast_ss(ip + kB + i);
            const __m256 v2 = _mm256_broadcast_ss(ip + 2 * kB + i);
#pragma GCC unroll 4
            for (int ii = 0; ii < NB; ++ii) {
              const __m256 w = _mm256_load_ps(wp + (i * NB + ii) * kB);
              acc[ii][0] = _mm256_fmadd_ps(v0, w, acc[ii][0]);
              acc[ii][1] = _mm256_fmadd_ps(v1, w, acc[ii][1]);
              acc[ii][2] = _mm256_fmadd_ps(v2, w, acc[ii][2]);
            }
          } else {
            // NB weight vectors + 1 broadcast pixel at a time + 12 accumulators.
            __m256 w[NB];
#pragma GCC unroll 4
            for (int ii = 0; ii < NB; ++ii) w[ii] = _mm256_load_ps(wp + (i * NB + ii) * kB);
#pragma GCC unroll 12
            for (int jj = 0; jj < UR; ++jj) {
              const __m256 v = _mm256_broadcast_ss(ip + jj * kB + i);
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
#pragma GCC unroll 12
    for (int jj = 0; jj < UR; ++jj) _mm256_store_ps(o + jj * kB, acc[ii][jj]);
  }
}

// All tiles of a group of NB output blocks on rows [y0, y1) of image n.
template <int NB, int UR>
void Rows(const Blocked& b, const float* in_b, const float* w_b, int n, int ob0, int y0, int y1, float* out_b) {
  const float* in_image = in_b + n * b.in_image();
  float* out_image = out_b + n * b.out_image();
  for (int y = y0; y < y1; ++y)
    for (int x0 = 0; x0 < b.wt; x0 += UR) Tile<NB, UR>(b, in_image, w_b, ob0, y, x0, out_image);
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
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), id = omp_get_thread_num();
    const std::int64_t begin = items * id / nt, end = items * (id + 1) / nt;
    for (std::int64_t item = begin; item < end; ++item) {
      const int y = static_cast<int>(item % b.ho);
      const int g = static_cast<int>((item / b.ho) % count);
      const int n = static_cast<int>(item / (static_cast<std::int64_t>(b.ho) * count));
      const Group& gr = groups[g];
      if (gr.nb == 4)
        Rows<4, 3>(b, in_b, w_b, n, gr.ob0, y, y + 1, out_b);
      else if (gr.nb == 2)
        Rows<2, 6>(b, in_b, w_b, n, gr.ob0, y, y + 1, out_b);
      else
        Rows<1, 12>(b, in_b, w_b, n, gr.ob0, y, y + 1, out_b);
    }
  }
}

// out (N, C, H, W) from out_b: plain copy (+ bias), or added to.
void FromBlocked(const float* out_b, const Blocked& b, int channels, int height, int width, const float* bias,
                 bool accumulate, float* out) {
  const std::int64_t rows = static_cast<std::int64_t>(b.n) * channels * height;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int y = static_cast<int>(r % height), ch = static_cast<int>((r / height) % channels);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(height) * channels));
    const float* src = out_b + n * b.out_image() + ((static_cast<std::size_t>(ch / kB) * b.ho + y) * b.wt) * kB + ch % kB;
    float* dst = out + r * width;
    if (accumulate) {
      for (int x = 0; x < width; ++x) dst[x] += src[static_cast<std::size_t>(x) * kB];
    } else {
      const float bv = bias != nullptr ? bias[ch] : 0.0f;
      for (int x = 0; x < width; ++x) dst[x] = src[static_cast<std::size_t>(x) * kB] + bv;
    }
  }
}

}  // namespace

bool BlockedConvAvailable(const Conv2dShape& s) { return s.stride == 1 && s.kernel % 2 == 1; }

void BlockedConvForward(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                        ConvWorkspace* ws) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels, H = s.in_height, W = s.in_width;
  const Blocked b = MakeBlocked(s.batch, Ci, Co, H, W, k);
  ws->columns.Resize(b.in_image() * b.n);
  ws->packed.Resize(b.weight_block() * b.ob);
  ws->staging.Resize(b.out_image() * b.n);
  ToBlocked(in, Ci, H, W, b, ws->columns.data());
  PackWeights(Co, Ci, b,
              [&](int o, int i, int ky, int kx) { return weight[((static_cast<std::size_t>(o) * Ci + i) * k + ky) * k + kx]; },
              ws->packed.data());
  BlockedCore(b, ws->columns.data(), ws->packed.data(), ws->staging.data());
  FromBlocked(ws->staging.data(), b, Co, H, W, bias, false, out);
  const std::size_t plane = static_cast<std::size_t>(H) * W, n = s.out_count();
  const std::int64_t chunks = static_cast<std::int64_t>((n + plane - 1) / plane);
  if (s.activation != Activation::kIdentity) {
#pragma omp parallel for schedule(static)
    for (std::int64_t c = 0; c < chunks; ++c)
      ActivationForward<float>(s.activation, out + c * plane, out + c * plane, std::min(plane, n - c * plane),
                               static_cast<float>(s.activation_scale));
  }
}

void BlockedConvInputGradient(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                              ConvWorkspace* ws) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels, H = s.in_height, W = s.in_width;
  // din = conv(g, W~): Co -> Ci channels, the taps mirrored.
  const Blocked b = MakeBlocked(s.batch, Co, Ci, H, W, k);
  ws->columns.Resize(b.in_image() * b.n);
  ws->packed.Resize(b.weight_block() * b.ob);
  ws->staging.Resize(b.out_image() * b.n);
  ToBlocked(g, Co, H, W, b, ws->columns.data());
  PackWeights(Ci, Co, b,
              [&](int i, int o, int ky, int kx) {
                return weight[((static_cast<std::size_t>(o) * Ci + i) * k + (k - 1 - ky)) * k + (k - 1 - kx)];
              },
              ws->packed.data());
  BlockedCore(b, ws->columns.data(), ws->packed.data(), ws->staging.data());
  FromBlocked(ws->staging.data(), b, Ci, H, W, nullptr, accumulate, din);
}

#else  // no AVX2

bool BlockedConvAvailable(const Conv2dShape&) { return false; }
void BlockedConvForward(const Conv2dShape&, const float*, const float*, const float*, float*, ConvWorkspace*) {}
void BlockedConvInputGradient(const Conv2dShape&, const float*, const float*, float*, bool, ConvWorkspace*) {}

#endif

}  // namespace zdepth::nn
