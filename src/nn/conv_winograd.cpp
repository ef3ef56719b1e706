// Winograd F(2x2, 3x3) (Lavin and Gray, "Fast Algorithms for Convolutional Neural Networks",
// 2016) in the channel-blocked layout (conv_blocked_layout.h), for the 3x3 stride-1 layers with
// even H and W: each 2x2 block of outputs from the 4x4 input tile around it as
// Y = A^T [ sum_i (G g_oi G^T) . (B^T d_i B) ] A, 16 products per (tile, o, i) instead of 36
// multiplies. The 16 element-wise products are 16 channel GEMMs, run as 1x1 blocked
// convolutions (BlockedCore's register tiles, conv_blocked_direct.cpp, kh = kw = 1) over the
// transformed tiles; the transforms work on whole blocks of kB channels.
//   B^T = [1 0 -1 0; 0 1 1 0; 0 -1 1 0; 0 1 0 -1]   G = [1 0 0; .5 .5 .5; .5 -.5 .5; 0 0 1]
//   A^T = [1 1 1 0; 0 1 -1 -1]
// 5x5 and 7x7 (k = 2 S + 1) run as S x S sub-kernels of 3x3 (conv_subkernels.cpp, which also
// holds the weight transform G g G^T): every sub-kernel reads the same transformed tiles,
// shifted on the tile grid, so the 16 GEMMs become S x S-tap blocked convolutions over a tile
// grid with S - 1 more rows and columns than the outputs'.
// Tile rows (n, ty) go in bands whose transformed tiles stay within kWinogradBandFloats
// (L3-sized), so the 16 products of a band are computed while its tiles are cached; for S > 1 a
// band stays in one image and holds S - 1 more tile rows, shared with the next band.
// The weight gradient runs as F(3x3, 2x2) over the same input tiles (WinogradWeightGradient).
#include "src/nn/conv_blocked.h"


#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "src/nn/conv_blocked_layout.h"

namespace zdepth::nn {

#if ZDEPTH_BLOCKED_BUILT

namespace ZDEPTH_BLOCKED_NS {
namespace {

// Tile-grid rows [r0, r0 + rows) (r = n gh + ty, gh x gw tiles per image) of in_b (blocked as
// b, padded by S) -> v, the 16 transformed planes (N' = 16 images of vb: (in_blocks, rows, gw, kB)
// each), v_xi = B^T d B of the 4 x 4 input at (2 ty, 2 tx).
void WinogradInput(const Blocked& b, const float* in_b, int gh, int gw, std::int64_t r0, int rows, float* v) {
  const int th = gh, tw = gw;
  const std::size_t plane = static_cast<std::size_t>(b.padded_height) * b.padded_width * kB;
  const std::size_t xi_stride = static_cast<std::size_t>(b.in_blocks) * rows * tw * kB;
#pragma omp parallel for schedule(static)
  for (std::int64_t u = 0; u < static_cast<std::int64_t>(rows) * b.in_blocks; ++u) {
    const int cb = static_cast<int>(u / rows), rr = static_cast<int>(u % rows);
    const std::int64_t r = r0 + rr;
    const int n = static_cast<int>(r / th), ty = static_cast<int>(r % th);
    const float* src =
        in_b + n * b.in_image() + cb * plane + static_cast<std::size_t>(2 * ty) * b.padded_width * kB;
    float* dst = v + (static_cast<std::size_t>(cb) * rows + rr) * tw * kB;
    for (int tx = 0; tx < tw; ++tx) {
      BVec t[4][4];
#pragma GCC unroll 4
      for (int c = 0; c < 4; ++c) {
        const float* col = src + static_cast<std::size_t>(2 * tx + c) * kB;
        const BVec d0 = VLoad(col), d1 = VLoad(col + b.padded_width * kB);
        const BVec d2 = VLoad(col + 2 * b.padded_width * kB);
        const BVec d3 = VLoad(col + 3 * b.padded_width * kB);
        t[0][c] = VSub(d0, d2);
        t[1][c] = VAdd(d1, d2);
        t[2][c] = VSub(d2, d1);
        t[3][c] = VSub(d1, d3);
      }
      float* at = dst + static_cast<std::size_t>(tx) * kB;
#pragma GCC unroll 4
      for (int a = 0; a < 4; ++a) {
        VStore(at + (4 * a + 0) * xi_stride, VSub(t[a][0], t[a][2]));
        VStore(at + (4 * a + 1) * xi_stride, VAdd(t[a][1], t[a][2]));
        VStore(at + (4 * a + 2) * xi_stride, VSub(t[a][2], t[a][1]));
        VStore(at + (4 * a + 3) * xi_stride, VSub(t[a][1], t[a][3]));
      }
    }
  }
}

// m (16 planes (out_blocks, rows, W/2, kB) of the band's products) -> out_b (blocked as b:
// images, out_blocks, H, W, kB) rows 2 ty, 2 ty + 1 of the band's tile rows: Y = A^T m A.
void WinogradOutput(const Blocked& b, const float* m, std::int64_t r0, int rows, float* out_b) {
  const int th = b.out_height / 2, tw = b.out_width / 2;
  const std::size_t xi_stride = static_cast<std::size_t>(b.out_blocks) * rows * tw * kB;
#pragma omp parallel for schedule(static)
  for (std::int64_t u = 0; u < static_cast<std::int64_t>(rows) * b.out_blocks; ++u) {
    const int cb = static_cast<int>(u / rows), rr = static_cast<int>(u % rows);
    const std::int64_t r = r0 + rr;
    const int n = static_cast<int>(r / th), ty = static_cast<int>(r % th);
    const float* src = m + (static_cast<std::size_t>(cb) * rows + rr) * tw * kB;
    float* dst0 =
        out_b + n * b.out_image() + ((static_cast<std::size_t>(cb) * b.out_height + 2 * ty) * b.out_width) * kB;
    float* dst1 = dst0 + static_cast<std::size_t>(b.out_width) * kB;
    for (int tx = 0; tx < tw; ++tx) {
      const float* at = src + static_cast<std::size_t>(tx) * kB;
      BVec s0[4], s1[4];
#pragma GCC unroll 4
      for (int c = 0; c < 4; ++c) {
        const BVec m0 = VLoad(at + (0 + c) * xi_stride), m1 = VLoad(at + (4 + c) * xi_stride);
        const BVec m2 = VLoad(at + (8 + c) * xi_stride), m3 = VLoad(at + (12 + c) * xi_stride);
        s0[c] = VAdd(VAdd(m0, m1), m2);
        s1[c] = VSub(VSub(m1, m2), m3);
      }
      float* o0 = dst0 + static_cast<std::size_t>(2 * tx) * kB;
      float* o1 = dst1 + static_cast<std::size_t>(2 * tx) * kB;
      VStore(o0, VAdd(VAdd(s0[0], s0[1]), s0[2]));
      VStore(o0 + kB, VSub(VSub(s0[1], s0[2]), s0[3]));
      VStore(o1, VAdd(VAdd(s1[0], s1[1]), s1[2]));
      VStore(o1 + kB, VSub(VSub(s1[1], s1[2]), s1[3]));
    }
  }
}

// WinogradConvolution (conv_blocked_layout.h) for either kind of taps.
template <typename F>
void WinogradCore(const Blocked& b, const float* in_b, int out_channels, int in_channels, const F& value,
                  float* out_b, ConvWorkspace* ws, std::size_t band_floats) {
  const int S = SubKernels(b.k), th = b.out_height / 2, tw = b.out_width / 2, gh = th + S - 1, gw = tw + S - 1;
  // Without a halo (S = 1) the bands run over the tile rows of all images; with one, over each
  // image's.
  const std::int64_t span = S == 1 ? static_cast<std::int64_t>(b.images) * th : th;
  const int image_passes = S == 1 ? 1 : b.images;
  // vb: one band as 16 images (one per product xi) of (rows + S - 1) x gw transformed tiles,
  // S x S taps, image xi with the packed weights of product xi; rows x tw outputs.
  const std::size_t per_row = static_cast<std::size_t>(16) * std::max(b.in_blocks, b.out_blocks) * gw * kB;
  const int band =
      static_cast<int>(std::clamp<std::int64_t>(static_cast<std::int64_t>(band_floats / per_row), 1, span));
  Blocked vb = b;
  vb.images = 16;
  vb.k = vb.kh = vb.kw = S;
  vb.stride = 1;
  vb.origin_y = vb.origin_x = vb.pad = 0;
  vb.padded_width = gw;
  vb.out_width = tw;
  const std::size_t pack_floats = vb.weight_block() * vb.out_blocks;
  const std::size_t v_floats = static_cast<std::size_t>(16) * b.in_blocks * (band + S - 1) * gw * kB;
  const std::size_t m_floats = static_cast<std::size_t>(16) * b.out_blocks * band * tw * kB;
  ws->winograd.Resize(16 * pack_floats + v_floats + m_floats);
  float* packed = ws->winograd.data();
  float* v = packed + 16 * pack_floats;
  float* m = v + v_floats;
  WinogradWeights(out_channels, in_channels, vb, value, packed, pack_floats);
  vb.weight_stride = pack_floats;
  for (int n = 0; n < image_passes; ++n)
    for (std::int64_t t0 = 0; t0 < span; t0 += band) {
      const int rows = static_cast<int>(std::min<std::int64_t>(band, span - t0));
      vb.padded_height = rows + S - 1;
      vb.out_height = rows;
      WinogradInput(b, in_b, gh, gw, n * gh + t0, rows + S - 1, v);
      BlockedCore(vb, v, packed, m);
      WinogradOutput(b, m, n * th + t0, rows, out_b);
    }
}

// dW by Winograd F(3x3, 2x2): per 2x2 tile of g, its contribution to the 3x3 dW is
// A^T [(G g G^T) . (B^T d B)] A with the forward's input transform B^T d B of the 4x4 input
// tile (so V is WinogradInput's), G = [1 0; .5 .5; .5 -.5; 0 -1] (its last row negated to
// match that B^T's last row [0 1 0 -1]) and A^T = [1 1 1 0; 0 1 -1 0; 0 1 1 1]. The sums over
// tiles are 16 channel GEMMs M_xi (Co x Ci) += Gt_xi^T V_xi, run by WeightGradientCore with
// 1x1 taps; dweight += A^T M A once at the end.

// Tile rows [r0, r0 + rows) of g_b (blocked as gb, read at the offset gpad) -> gt, 16 planes
// of (out_blocks, rows, W/2, kB): G g G^T of each 2x2 tile.
void WinogradGradientTiles(const Blocked& gb, int gpad, int th, int tw, const float* g_b, std::int64_t r0, int rows,
                           float* gt) {
  const int blocks = gb.in_blocks;
  const std::size_t plane = static_cast<std::size_t>(gb.padded_height) * gb.padded_width * kB;
  const std::size_t xi_stride = static_cast<std::size_t>(blocks) * rows * tw * kB;
  const BVec half = VSet1(0.5f);
#pragma omp parallel for schedule(static)
  for (std::int64_t u = 0; u < static_cast<std::int64_t>(rows) * blocks; ++u) {
    const int cb = static_cast<int>(u / rows), rr = static_cast<int>(u % rows);
    const std::int64_t r = r0 + rr;
    const int n = static_cast<int>(r / th), ty = static_cast<int>(r % th);
    const float* src = g_b + n * gb.in_image() + cb * plane +
                       (static_cast<std::size_t>(2 * ty + gpad) * gb.padded_width + gpad) * kB;
    float* dst = gt + (static_cast<std::size_t>(cb) * rows + rr) * tw * kB;
    for (int tx = 0; tx < tw; ++tx) {
      const float* at = src + static_cast<std::size_t>(2 * tx) * kB;
      const BVec g00 = VLoad(at), g01 = VLoad(at + kB);
      const BVec g10 = VLoad(at + gb.padded_width * kB);
      const BVec g11 = VLoad(at + gb.padded_width * kB + kB);
      // G g: rows g0, (g0 + g1) / 2, (g0 - g1) / 2, -g1, each a pair (x0, x1).
      const BVec t[4][2] = {{g00, g01},
                              {VMul(half, VAdd(g00, g10)), VMul(half, VAdd(g01, g11))},
                              {VMul(half, VSub(g00, g10)), VMul(half, VSub(g01, g11))},
                              {VSub(VZero(), g10), VSub(VZero(), g11)}};
      float* o = dst + static_cast<std::size_t>(tx) * kB;
#pragma GCC unroll 4
      for (int a = 0; a < 4; ++a) {
        VStore(o + (4 * a + 0) * xi_stride, t[a][0]);
        VStore(o + (4 * a + 1) * xi_stride, VMul(half, VAdd(t[a][0], t[a][1])));
        VStore(o + (4 * a + 2) * xi_stride, VMul(half, VSub(t[a][0], t[a][1])));
        VStore(o + (4 * a + 3) * xi_stride, VSub(VZero(), t[a][1]));
      }
    }
  }
}

}  // namespace

// For a 3x3, 5x5 or 7x7 stride-1 correlation from conv_in to conv_out channels (the layer's, or
// swapped for dL/din); the bounds were measured with layer_passes_benchmark on the 3x3 layers
// (how to run it, and the per-layer timings: docs/performance.md, results/benchmarks/). With
// fewer than 32 channels on either side (upconv1: 32 -> 16 at 512 x 256) the 16 GEMMs are too
// thin to pay for the transforms' memory traffic. The forward and dL/din need >= 32 tiles
// (kWinogradMinTiles: the 16 x 8 layers at batch 1 have 32, and with the vectorized weight
// transform Winograd beat the direct kernels there); the dW >= 128 (at 32 tiles its 16
// (Co x Ci) reductions were slower than the direct dW), >= 256 with the wide tiles of AVX-512VL
// builds (whose direct dW was faster on the 16 x 8 layers' 128 tiles). All measured on 8-lane
// blocks; the 16-lane compilation takes the same bounds.
constexpr std::int64_t kWinogradWeightGradientMinTiles = kTileAccumulators >= 24 ? 256 : 128;

bool WinogradApplies(const Conv2dShape& s, int conv_in, int conv_out, std::int64_t min_tiles) {
  const std::int64_t tiles = static_cast<std::int64_t>(s.batch) * (s.in_height / 2) * (s.in_width / 2);
  return (s.kernel == 3 || s.kernel == 5 || s.kernel == 7) && s.stride == 1 && s.in_height % 2 == 0 &&
         s.in_width % 2 == 0 && conv_in >= 32 && conv_out >= 32 && tiles >= min_tiles;
}
bool WinogradWeightGradientApplies(const Conv2dShape& s) {
  return WinogradApplies(s, s.in_channels, s.out_channels, kWinogradWeightGradientMinTiles);
}

void WinogradConvolution(const Blocked& b, const float* in_b, int out_channels, int in_channels,
                         const LayerTaps& value, float* out_b, ConvWorkspace* ws, std::size_t band_floats) {
  WinogradCore(b, in_b, out_channels, in_channels, value, out_b, ws, band_floats);
}

void WinogradConvolution(const Blocked& b, const float* in_b, int out_channels, int in_channels,
                         const MirroredTaps& value, float* out_b, ConvWorkspace* ws, std::size_t band_floats) {
  WinogradCore(b, in_b, out_channels, in_channels, value, out_b, ws, band_floats);
}

// dweight (Co, Ci, k, k) += the k x k stride-1 dW (k = 3, 5, 7) of in_b (blocked as b, padded
// by S) and g_b (blocked as gb, offset gpad); H and W even. With S x S sub-kernels (the
// forward's split) each GEMM is an S x S-tap dW over the tile grid: M_xi(o, i, a, c) += sum over
// tiles t of Gt_xi(o, t) V_xi(i, t + (a, c)), and each sub-kernel's 3 x 3 A^T M A adds to the
// taps it owns (AddSubKernelWeightGradients, conv_subkernels.cpp).
void WinogradWeightGradient(const Conv2dShape& s, const Blocked& b, const float* in_b, const Blocked& gb, int gpad,
                            const float* g_b, float* dweight, ConvWorkspace* ws, std::size_t band_floats) {
  const int Ci = s.in_channels, Co = s.out_channels, k = s.kernel, S = SubKernels(k);
  const int th = b.out_height / 2, tw = b.out_width / 2, gh = th + S - 1, gw = tw + S - 1;
  const std::int64_t span = S == 1 ? static_cast<std::int64_t>(b.images) * th : th;
  const int image_passes = S == 1 ? 1 : b.images;
  // Each GEMM reads one product's planes only, so a band may hold 16 x band_floats: one
  // product's tiles stay within band_floats. Fewer bands, fewer passes over M's Co x Ci.
  const std::size_t per_row =
      (static_cast<std::size_t>(b.in_blocks) * gw + static_cast<std::size_t>(b.out_blocks) * tw) * kB;
  const int band =
      static_cast<int>(std::clamp<std::int64_t>(static_cast<std::int64_t>(band_floats / per_row), 1, span));
  const std::size_t v_floats = static_cast<std::size_t>(16) * b.in_blocks * (band + S - 1) * gw * kB;
  const std::size_t gt_floats = static_cast<std::size_t>(16) * b.out_blocks * band * tw * kB;
  const std::size_t m_floats = static_cast<std::size_t>(Co) * Ci * S * S;
  ws->winograd.Resize(v_floats + gt_floats + 16 * m_floats);
  float* v = ws->winograd.data();
  float* gt = v + v_floats;
  float* m = gt + gt_floats;
  std::memset(m, 0, sizeof(float) * 16 * m_floats);
  Conv2dShape ss = s;
  ss.kernel = S;
  for (int n = 0; n < image_passes; ++n)
    for (std::int64_t t0 = 0; t0 < span; t0 += band) {
      const int rows = static_cast<int>(std::min<std::int64_t>(band, span - t0));
      // One product's planes.
      const std::size_t v_xi = static_cast<std::size_t>(b.in_blocks) * (rows + S - 1) * gw * kB;
      const std::size_t gt_xi = static_cast<std::size_t>(b.out_blocks) * rows * tw * kB;
      WinogradInput(b, in_b, gh, gw, n * gh + t0, rows + S - 1, v);
      WinogradGradientTiles(gb, gpad, th, tw, g_b, n * th + t0, rows, gt);
      // One product xi: V_xi as one image of (rows + S - 1) x gw tiles (Ci blocks), Gt_xi of
      // rows x tw (Co blocks), S x S taps.
      Blocked vb = b;
      vb.images = 1;
      vb.k = vb.kh = vb.kw = S;
      vb.stride = 1;
      vb.origin_y = vb.origin_x = vb.pad = 0;
      vb.padded_height = rows + S - 1;
      vb.padded_width = gw;
      vb.out_height = rows;
      vb.out_width = tw;
      Blocked gv = vb;
      gv.in_blocks = b.out_blocks;
      gv.padded_height = rows;
      gv.padded_width = tw;
      for (int xi = 0; xi < 16; ++xi)
        WeightGradientCore(ss, vb, v + xi * v_xi, gv, 0, gt + xi * gt_xi, m + xi * m_floats, &ws->packed);
    }
  AddSubKernelWeightGradients(m, m_floats, Co, Ci, k, dweight);
}

}  // namespace ZDEPTH_BLOCKED_NS

namespace ZDEPTH_BLOCKED_API_NS {

bool BlockedConvUsesWinograd(const Conv2dShape& s, bool input_gradient) {
  return input_gradient ? ZDEPTH_BLOCKED_NS::WinogradApplies(s, s.out_channels, s.in_channels)
                        : ZDEPTH_BLOCKED_NS::WinogradApplies(s, s.in_channels, s.out_channels);
}

bool BlockedConvWeightGradientUsesWinograd(const Conv2dShape& s) {
  return ZDEPTH_BLOCKED_NS::WinogradWeightGradientApplies(s);
}

bool BlockedConvWinogradPossible(const Conv2dShape& s, bool input_gradient) {
  return input_gradient ? ZDEPTH_BLOCKED_NS::WinogradApplies(s, s.out_channels, s.in_channels, 1)
                        : ZDEPTH_BLOCKED_NS::WinogradApplies(s, s.in_channels, s.out_channels, 1);
}

}  // namespace ZDEPTH_BLOCKED_API_NS

#else  // not built: stubs, never routed to (Available is false)

namespace ZDEPTH_BLOCKED_API_NS {

bool BlockedConvUsesWinograd(const Conv2dShape&, bool) { return false; }
bool BlockedConvWeightGradientUsesWinograd(const Conv2dShape&) { return false; }
bool BlockedConvWinogradPossible(const Conv2dShape&, bool) { return false; }

}  // namespace ZDEPTH_BLOCKED_API_NS

#endif

}  // namespace zdepth::nn
