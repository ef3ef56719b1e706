#include "src/nn/conv_kernels.h"

#include "src/nn/simd.h"

#if defined(ZDEPTH_SIMD_KERNELS)

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <cstdint>

namespace zdepth::nn::kernels {
namespace {

using simd::kLanes;
using simd::Mask;
using simd::Vec;

// Reduction chunk (taps of all channels in one pass) and packed-A block per thread pass:
// sized so that a chunk of source rows stays in L1 and the A block in L2 (48 KB / 1 MB).
constexpr int kChunkTaps = 256;
constexpr std::size_t kABlockBytes = 256 * 1024;
constexpr std::size_t kGradientBlockFloats = 64 * 1024;

// One tap of a register tile: load 16 NV source floats at sp (masked at tile borders) and
// add A(i, j) times them to acc[i][.] for the MR rows. Named registers, not an array: GCC 12
// spills an array of loaded vectors. Inlined into the two loops below, which copy the
// accumulators into locals so that GCC keeps them in registers.
template <int MR, int NV, bool kMasked>
__attribute__((always_inline)) inline void TapUpdate(const float* sp, const Mask* mk, const float* const* rows,
                                                     std::ptrdiff_t j, Vec (&acc)[MR][NV]) {
  Vec b0, b1, b2, b3;
  if constexpr (kMasked) {
    b0 = simd::LoadMasked(mk[0], sp);
    b1 = b2 = b3 = b0;
    if constexpr (NV > 1) b1 = simd::LoadMasked(mk[1], sp + kLanes);
    if constexpr (NV > 2) b2 = simd::LoadMasked(mk[2], sp + 2 * kLanes);
    if constexpr (NV > 3) b3 = simd::LoadMasked(mk[3], sp + 3 * kLanes);
  } else {
    b0 = simd::Load(sp);
    b1 = b2 = b3 = b0;
    if constexpr (NV > 1) b1 = simd::Load(sp + kLanes);
    if constexpr (NV > 2) b2 = simd::Load(sp + 2 * kLanes);
    if constexpr (NV > 3) b3 = simd::Load(sp + 3 * kLanes);
  }
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i) {
    const Vec ai = simd::Set1(rows[i][j]);
    acc[i][0] = simd::Fma(ai, b0, acc[i][0]);
    if constexpr (NV > 1) acc[i][1] = simd::Fma(ai, b1, acc[i][1]);
    if constexpr (NV > 2) acc[i][2] = simd::Fma(ai, b2, acc[i][2]);
    if constexpr (NV > 3) acc[i][3] = simd::Fma(ai, b3, acc[i][3]);
  }
}

template <int MR, int NV>
__attribute__((always_inline)) inline void LoadTile(const Vec* acc_io, Vec (&acc)[MR][NV]) {
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) acc[i][v] = acc_io[i * NV + v];
}

template <int MR, int NV>
__attribute__((always_inline)) inline void StoreTile(const Vec (&acc)[MR][NV], Vec* acc_io) {
#pragma GCC unroll 16
  for (int i = 0; i < MR; ++i)
#pragma GCC unroll 4
    for (int v = 0; v < NV; ++v) acc_io[i * NV + v] = acc[i][v];
}

// acc[MR][NV] += sum over cc channels and the valid taps of A x source, MR x 16 NV outputs.
// A(row i, reduction index j) = a_rows[i][j * step]: MR consecutive floats of a packed block
// (step MR) or MR rows of a matrix read in place, which spares copies of the weights. Tiles
// away from the borders skip the masks (their loads would wait on the mask loads).
template <int MR, int NV, bool kMasked>
inline void TileKernel(const float* const* a_rows, std::ptrdiff_t step, int cc, int taps, int ty0, int ty1,
                       int tx_count, const float* s0, std::ptrdiff_t channel_stride, const std::ptrdiff_t* row_off,
                       const std::ptrdiff_t* col_off, const Mask* masks, Vec* acc_io) {
  Vec acc[MR][NV];
  LoadTile<MR, NV>(acc_io, acc);
  const float* rows[MR];
  for (int i = 0; i < MR; ++i) rows[i] = a_rows[i];
  for (int c = 0; c < cc; ++c) {
    const float* sc = s0 + c * channel_stride;
    std::ptrdiff_t j = (static_cast<std::ptrdiff_t>(c) * taps + ty0 * tx_count) * step;
    for (int ty = ty0; ty < ty1; ++ty) {
      const float* sr = sc + row_off[ty];
      for (int tx = 0; tx < tx_count; ++tx, j += step)
        TapUpdate<MR, NV, kMasked>(sr + col_off[tx], masks + tx * NV, rows, j, acc);
    }
  }
  StoreTile<MR, NV>(acc, acc_io);
}

// The same for a single tap (the im2col path: a 1 x 1 "convolution" over the columns'
// rows): one pointer step per channel, no tap loops, which otherwise cost as much as the
// 24 FMAs of a channel.
template <int MR, int NV, bool kMasked>
inline void SingleTapKernel(const float* const* a_rows, std::ptrdiff_t step, int cc, const float* s0,
                            std::ptrdiff_t channel_stride, const Mask* masks, Vec* acc_io) {
  Vec acc[MR][NV];
  LoadTile<MR, NV>(acc_io, acc);
  const float* rows[MR];
  for (int i = 0; i < MR; ++i) rows[i] = a_rows[i];
  const float* sp = s0;
  std::ptrdiff_t j = 0;
  for (int c = 0; c < cc; ++c, sp += channel_stride, j += step) TapUpdate<MR, NV, kMasked>(sp, masks, rows, j, acc);
  StoreTile<MR, NV>(acc, acc_io);
}

template <int MR, int NV>
void RowConvolutionT(const RowSource& src, const TapGrid& taps, const AOperand& a, const float* bias, Activation act,
                     float act_scale, bool accumulate, const RowTarget& out) {
  constexpr int NR = kLanes * NV;
  const int M = out.channels, C = src.channels, T = taps.taps(), TX = taps.tx;
  const int mblocks = (M + MR - 1) / MR;
  const int tiles = (out.cols + NR - 1) / NR;
  const int chunk_c = std::max(1, std::min(C, kChunkTaps / T));
  const int nchunks = (C + chunk_c - 1) / chunk_c;
  const std::size_t block_bytes = static_cast<std::size_t>(chunk_c) * T * MR * sizeof(float);
  // Groups of MR-blocks whose A chunk fits kABlockBytes, all of (nearly) the same size: the
  // threads split the (group, row, tile) items evenly, so unequal groups would idle one.
  const int max_blocks =
      static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(mblocks, kABlockBytes / block_bytes)));
  const int mgroups = (mblocks + max_blocks - 1) / max_blocks;
  const int group_blocks = (mblocks + mgroups - 1) / mgroups;
  const std::int64_t per_image = static_cast<std::int64_t>(out.rows) * tiles;
  const std::int64_t per_group = per_image * src.images;
  const std::int64_t items = mgroups * per_group;
  const int threads = items >= 2 ? omp_get_max_threads() : 1;

#pragma omp parallel num_threads(threads)
  {
    const int nt = omp_get_num_threads(), id = omp_get_thread_num();
    // A fixed contiguous share per thread, the same for every chunk: a tile's chunks are
    // always summed by one thread in one order (deterministic for any thread count).
    const std::int64_t begin = items * id / nt, end = items * (id + 1) / nt;
    std::ptrdiff_t row_off[kMaxTapSide] = {}, col_off[kMaxTapSide] = {};
    Mask masks[kMaxTapSide * NV];
    for (int tx = 0; tx < TX; ++tx) col_off[tx] = taps.dx[tx] + taps.plane_offset[tx];
    for (int chunk = 0; chunk < nchunks; ++chunk) {
      const int c0 = chunk * chunk_c, cc = std::min(chunk_c, C - c0);
      const bool first = chunk == 0, last = chunk == nchunks - 1;
      for (std::int64_t item = begin; item < end; ++item) {
        const int group = static_cast<int>(item / per_group);
        const int n = static_cast<int>((item % per_group) / per_image);
        const int rem = static_cast<int>(item % per_image);
        const int y = rem / tiles, x0 = (rem % tiles) * NR;
        float* out_image = out.data + n * out.image_stride;
        int ty0 = 0, ty1 = 0;
        bool any = false;
        for (int ty = 0; ty < taps.ty; ++ty) {
          const int r = taps.ystep * y + taps.dy[ty];
          if (r < 0 || r >= src.rows) continue;
          if (!any) ty0 = ty;
          ty1 = ty + 1;
          any = true;
          row_off[ty] = static_cast<std::ptrdiff_t>(r) * src.row_stride;
        }
        for (int tx = 0; tx < TX; ++tx)
          for (int v = 0; v < NV; ++v) {
            const int x = x0 + kLanes * v, sx = x + taps.dx[tx];
            masks[tx * NV + v] = simd::LaneRange(-sx, taps.cols[tx] - sx) & simd::LaneRange(0, out.cols - x);
          }
        bool full = true;
        for (int q = 0; q < TX * NV; ++q) full = full && masks[q] == simd::kFullMask;
        Mask store_mask[NV];
        for (int v = 0; v < NV; ++v) store_mask[v] = simd::LaneRange(0, out.cols - x0 - kLanes * v);
        const int len = std::min(NR, out.cols - x0);
        const float* s0 = src.data + n * src.image_stride + c0 * src.channel_stride + x0;
        const int mb1 = std::min(mblocks, (group + 1) * group_blocks);
        for (int mb = group * group_blocks; mb < mb1; ++mb) {
          alignas(64) Vec acc[MR * NV];
          const int rows_here = std::min(MR, M - mb * MR);
          for (int i = 0; i < MR; ++i) {
            float* orow = out_image + (mb * MR + i) * out.channel_stride + y * out.row_stride + x0;
            for (int v = 0; v < NV; ++v)
              acc[i * NV + v] = (i < rows_here && (!first || accumulate))
                                    ? simd::LoadMasked(store_mask[v], orow + kLanes * v)
                                    : simd::Zero();
          }
          const float* a_rows[MR];
          std::ptrdiff_t step = MR;
          if (a.packed) {
            const float* block = a.data + (static_cast<std::size_t>(mb) * C + c0) * T * MR;
            for (int i = 0; i < MR; ++i) a_rows[i] = block + i;
          } else {
            // Rows past M repeat the last one; their sums are never stored.
            for (int i = 0; i < MR; ++i)
              a_rows[i] = a.data + std::min(mb * MR + i, M - 1) * a.row_stride + c0 * T * a.column_stride;
            step = a.column_stride;
          }
          if (!any) {
          } else if (T == 1) {
            const float* s1 = s0 + row_off[0] + col_off[0];
            if (full)
              SingleTapKernel<MR, NV, false>(a_rows, step, cc, s1, src.channel_stride, masks, acc);
            else
              SingleTapKernel<MR, NV, true>(a_rows, step, cc, s1, src.channel_stride, masks, acc);
          } else if (full) {
            TileKernel<MR, NV, false>(a_rows, step, cc, T, ty0, ty1, TX, s0, src.channel_stride, row_off, col_off,
                                      masks, acc);
          } else {
            TileKernel<MR, NV, true>(a_rows, step, cc, T, ty0, ty1, TX, s0, src.channel_stride, row_off, col_off,
                                     masks, acc);
          }
          for (int i = 0; i < rows_here; ++i) {
            float* orow = out_image + (mb * MR + i) * out.channel_stride + y * out.row_stride + x0;
            const Vec b = (last && bias != nullptr) ? simd::Set1(bias[mb * MR + i]) : simd::Zero();
            for (int v = 0; v < NV; ++v)
              simd::StoreMasked(orow + kLanes * v, store_mask[v], simd::Add(acc[i * NV + v], b));
            if (last && act != Activation::kIdentity) ActivationForward<float>(act, orow, orow, len, act_scale);
          }
        }
      }
    }
  }
}

// Per-layer lane masks of RowWeightGradient: g rows and each tap column, per vector chunk.
struct RowMasks {
  int chunks = 0, q0 = 0, q1 = 0;  // [q0, q1): chunks without any partial lane
  Mask g[kMaxRowColumns / kLanes];
  Mask tap[kMaxTapSide][kMaxRowColumns / kLanes];
};

// The weight gradient's register tile: kMW gradient planes x kNT (channel, tap) sources, as
// many accumulators as the register file holds beside the kMW loaded g vectors and one source
// (32 registers: 4 x 6; AVX2's 16: 2 x 6).
#if defined(__AVX512F__)
constexpr int kMW = 4, kNT = 6;
#else
constexpr int kMW = 2, kNT = 6;
#endif

// One kMW x kNT item: gradient planes (null past the last channel) and (channel, tap) sources.
struct DotTaps {
  const float* g[kMW];
  const float* base[kNT];
  int tx[kNT], dy[kNT];
  bool valid[kNT];
};

// Rows read for taps outside the image (and for channels past the last): all zeros, with
// slack for the tap offsets on either side.
alignas(64) const float kZeroRow[kMaxRowColumns + 2 * 64] = {};

using simd::InRegister;

// acc[i kNT + j] += g_i(x..) src_j(x..) for one vector chunk; the g vectors are named
// registers (an array of them is spilled by GCC 12).
template <bool kMasked>
__attribute__((always_inline)) inline void DotChunk(int x, Mask gm, const Mask* const* mk, int q,
                                                    const float* const* gr, const float* const* sr,
                                                    Vec (&acc)[kMW * kNT]) {
  auto load = [&](Mask m, const float* p) { return kMasked ? simd::LoadMasked(m, p) : simd::Load(p); };
  const Vec v0 = load(gm, gr[0] + x);
  Vec v1 = v0, v2 = v0, v3 = v0;
  if constexpr (kMW > 1) v1 = load(gm, gr[1] + x);
  if constexpr (kMW > 2) v2 = load(gm, gr[2] + x);
  if constexpr (kMW > 3) v3 = load(gm, gr[3] + x);
#pragma GCC unroll 6
  for (int j = 0; j < kNT; ++j) {
    const Vec s = InRegister(load(kMasked ? mk[j][q] : simd::kFullMask, sr[j] + x));
    acc[j] = simd::Fma(v0, s, acc[j]);
    if constexpr (kMW > 1) acc[kNT + j] = simd::Fma(v1, s, acc[kNT + j]);
    if constexpr (kMW > 2) acc[2 * kNT + j] = simd::Fma(v2, s, acc[2 * kNT + j]);
    if constexpr (kMW > 3) acc[3 * kNT + j] = simd::Fma(v3, s, acc[3 * kNT + j]);
  }
}

// acc[i kNT + j] += sum_x g_i(y, x) src_j(y, x) over one row; locals keep the accumulators in
// registers (GCC 12 spills them when they live in the caller's array).
inline void DotRow(const RowSource& src, int ystep, int y, int cols, const RowMasks& masks, const DotTaps& tp,
                   Vec* acc_io) {
  const float* gr[kMW];
  for (int i = 0; i < kMW; ++i)
    gr[i] = tp.g[i] != nullptr ? tp.g[i] + static_cast<std::size_t>(y) * cols : kZeroRow + 64;
  const float* sr[kNT];
  const Mask* mk[kNT];
  for (int j = 0; j < kNT; ++j) {
    const int r = ystep * y + tp.dy[j];
    const bool ok = tp.valid[j] && r >= 0 && r < src.rows;
    sr[j] = ok ? tp.base[j] + static_cast<std::ptrdiff_t>(r) * src.row_stride : kZeroRow + 64;
    mk[j] = masks.tap[tp.tx[j]];
  }
  Vec acc[kMW * kNT];
#pragma GCC unroll 24
  for (int a = 0; a < kMW * kNT; ++a) acc[a] = acc_io[a];
  for (int q = 0; q < masks.q0; ++q) DotChunk<true>(kLanes * q, masks.g[q], mk, q, gr, sr, acc);
  for (int x = kLanes * masks.q0; x < kLanes * masks.q1; x += kLanes)
    DotChunk<false>(x, simd::kFullMask, mk, 0, gr, sr, acc);
  for (int q = std::max(masks.q1, masks.q0); q < masks.chunks; ++q)
    DotChunk<true>(kLanes * q, masks.g[q], mk, q, gr, sr, acc);
#pragma GCC unroll 24
  for (int a = 0; a < kMW * kNT; ++a) acc_io[a] = acc[a];
}

}  // namespace

TileShape ChooseTile(int out_channels, int cols) {
  // Cost = computed (padded) outputs / relative speed of the tile. The full tiles keep as
  // many accumulators busy as the registers allow (24 of AVX-512's 32, 12 of AVX2's 16);
  // smaller ones are latency-bound (speeds measured on Zen 5 and Zen 1).
  struct Candidate {
    int mr, nv;
    double speed;
  };
#if defined(__AVX512F__)
  static constexpr Candidate kWide[] = {{6, 4, 1.0}, {4, 4, 0.9}, {2, 4, 0.5}, {1, 4, 0.28}};
  static constexpr Candidate kNarrow[] = {{12, 2, 1.0}, {6, 2, 0.75}, {4, 2, 0.55}, {2, 2, 0.3}, {1, 2, 0.16}};
#else
  static constexpr Candidate kWide[] = {{4, 3, 1.0}, {6, 2, 1.0}, {2, 3, 0.55}, {1, 3, 0.3}};
  static constexpr Candidate kNarrow[] = {{12, 1, 1.0}, {6, 1, 0.6}, {4, 1, 0.45}, {2, 1, 0.25}, {1, 1, 0.13}};
#endif
  const bool wide = cols >= 4 * kLanes;
  TileShape best;
  double best_cost = 1e300;
  auto consider = [&](const Candidate& k) {
    const double padded_m = static_cast<double>((out_channels + k.mr - 1) / k.mr) * k.mr;
    const double padded_x = static_cast<double>((cols + kLanes * k.nv - 1) / (kLanes * k.nv)) * kLanes * k.nv;
    const double cost = padded_m * padded_x / k.speed;
    if (cost < best_cost) {
      best_cost = cost;
      best = {k.mr, k.nv};
    }
  };
  if (wide) {
    for (const auto& k : kWide) consider(k);
  } else {
    for (const auto& k : kNarrow) consider(k);
  }
  return best;
}

void RowConvolution(const RowSource& src, const TapGrid& taps, const AOperand& a, TileShape tile, const float* bias,
                    Activation act, float act_scale, bool accumulate, const RowTarget& out) {
  assert(taps.ty <= kMaxTapSide && taps.tx <= kMaxTapSide);
#define ZDEPTH_TILE(MR, NV)                                                                  \
  if (tile.mr == MR && tile.nv == NV) {                                                      \
    RowConvolutionT<MR, NV>(src, taps, a, bias, act, act_scale, accumulate, out);             \
    return;                                                                                  \
  }
#if defined(__AVX512F__)
  ZDEPTH_TILE(6, 4)
  ZDEPTH_TILE(4, 4)
  ZDEPTH_TILE(2, 4)
  ZDEPTH_TILE(1, 4)
  ZDEPTH_TILE(12, 2)
  ZDEPTH_TILE(6, 2)
  ZDEPTH_TILE(4, 2)
  ZDEPTH_TILE(2, 2)
  ZDEPTH_TILE(1, 2)
#else
  ZDEPTH_TILE(4, 3)
  ZDEPTH_TILE(6, 2)
  ZDEPTH_TILE(2, 3)
  ZDEPTH_TILE(1, 3)
  ZDEPTH_TILE(12, 1)
  ZDEPTH_TILE(6, 1)
  ZDEPTH_TILE(4, 1)
  ZDEPTH_TILE(2, 1)
  ZDEPTH_TILE(1, 1)
#endif
#undef ZDEPTH_TILE
  assert(false && "tile shape without a kernel");
}

void RowWeightGradient(const RowSource& src, const TapGrid& taps, const float* g, int m, int rows, int cols,
                       float* dweight) {
  constexpr int MW = kMW, NT = kNT;
  const int T = taps.taps(), TX = taps.tx, K = src.channels * T;
  const int mgroups = (m + MW - 1) / MW, kgroups = (K + NT - 1) / NT;
  const int items = mgroups * kgroups;
  const int nchunks = (cols + kLanes - 1) / kLanes;
  assert(nchunks <= kMaxRowColumns / kLanes);
  RowMasks masks;
  masks.chunks = nchunks;
  for (int q = 0; q < nchunks; ++q) {
    masks.g[q] = simd::LaneRange(0, cols - kLanes * q);
    for (int tx = 0; tx < TX; ++tx) {
      const int sx = kLanes * q + taps.dx[tx];
      masks.tap[tx][q] = simd::LaneRange(-sx, taps.cols[tx] - sx) & masks.g[q];
    }
  }
  // Chunks where every lane of every tap is inside the row run without masks.
  masks.q0 = nchunks;
  masks.q1 = 0;
  for (int q = 0; q < nchunks; ++q) {
    bool full = masks.g[q] == simd::kFullMask;
    for (int tx = 0; tx < TX; ++tx) full = full && masks.tap[tx][q] == simd::kFullMask;
    if (full) {
      masks.q0 = std::min(masks.q0, q);
      masks.q1 = q + 1;
    }
  }
  if (masks.q1 <= masks.q0) masks.q0 = masks.q1 = 0;
  const std::size_t per_row = static_cast<std::size_t>(m + src.channels * taps.ystep) * cols;
  // Row blocks that keep g and the source rows of a block in L2, but long enough (>= 64
  // chunks) that the 24 horizontal sums per item and block stay cheap.
  const int block_rows = static_cast<int>(std::max<std::size_t>(
      (64 + nchunks - 1) / nchunks, kGradientBlockFloats / std::max<std::size_t>(1, per_row)));
  const std::size_t plane = static_cast<std::size_t>(rows) * cols;

#pragma omp parallel
  {
    // A fixed contiguous share of the items per thread for the whole call: each dW entry is
    // summed by one thread over images and row blocks in order, and no barrier is needed.
    const int nt = omp_get_num_threads(), id = omp_get_thread_num();
    const int begin = static_cast<int>(static_cast<std::int64_t>(items) * id / nt);
    const int end = static_cast<int>(static_cast<std::int64_t>(items) * (id + 1) / nt);
    for (int n = 0; n < src.images; ++n) {
      RowSource image = src;
      image.data = src.data + n * src.image_stride;
      const float* g_image = g + static_cast<std::size_t>(n) * m * plane;
      for (int y0 = 0; y0 < rows; y0 += block_rows) {
        const int y1 = std::min(rows, y0 + block_rows);
        for (int item = begin; item < end; ++item) {
          const int mg = item / kgroups, kg = item % kgroups;
          DotTaps tp;
          for (int i = 0; i < MW; ++i) {
            const int mi = mg * MW + i;
            tp.g[i] = mi < m ? g_image + mi * plane : nullptr;
          }
          for (int j = 0; j < NT; ++j) {
            const int k = kg * NT + j;
            tp.valid[j] = k < K;
            const int kk = std::min(k, K - 1), c = kk / T, t = kk % T, ty = t / TX, tx = t % TX;
            tp.base[j] = image.data + c * image.channel_stride + taps.plane_offset[tx] + taps.dx[tx];
            tp.tx[j] = tx;
            tp.dy[j] = taps.dy[ty];
          }
          Vec acc[MW * NT];
          for (int a = 0; a < MW * NT; ++a) acc[a] = simd::Zero();
          for (int y = y0; y < y1; ++y) DotRow(image, taps.ystep, y, cols, masks, tp, acc);
          for (int i = 0; i < MW; ++i) {
            const int mi = mg * MW + i;
            if (mi >= m) break;
            for (int j = 0; j < NT; ++j)
              if (tp.valid[j])
                dweight[static_cast<std::size_t>(mi) * K + kg * NT + j] += simd::ReduceAdd(acc[i * NT + j]);
          }
        }
      }
    }
  }
}

}  // namespace zdepth::nn::kernels

#endif  // ZDEPTH_SIMD_KERNELS
