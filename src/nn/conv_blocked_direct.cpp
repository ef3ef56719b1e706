// The direct convolution in the channel-blocked layout (conv_blocked_layout.h): register tiles
// of UR pixels x NB output blocks for the forward and dL/din (the stride-2 dL/din by input
// parity), tiles of NOB output blocks x NI input channels for dW; and the passes of
// conv_blocked.h, which run Winograd (conv_winograd.cpp) where BlockedConvUsesWinograd says so
// and these kernels elsewhere.
#include "src/nn/conv_blocked.h"


#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "src/nn/conv_blocked_layout.h"
#include "src/nn/conv_kernels.h"

namespace zdepth::nn {

#if ZDEPTH_BLOCKED_BUILT

namespace ZDEPTH_BLOCKED_NS {
namespace {

constexpr std::size_t kWeightChunkBytes = 192 * 1024;  // of Zen 1's 512 KB L2 per core

// One tile: UR pixels (x0 ..) of row y, NB output blocks (out_block0 ..), the whole reduction;
// the last input block's zero channels are skipped (enc1a has 3 of the block's kB).
template <int NB, int UR, int STRIDE>
inline void Tile(const Blocked& b, const float* in_image, const float* w_b, int out_block0, int y, int x0,
                 int in_block0, int in_block1, float* out_image) {
  constexpr int P = STRIDE * kB;  // floats between the tile's consecutive input pixels
  BVec acc[NB][UR];
#pragma GCC unroll 4
  for (int ii = 0; ii < NB; ++ii) {
    const float* o =
        out_image + ((static_cast<std::size_t>(out_block0 + ii) * b.out_height + y) * b.out_width + x0) * kB;
#pragma GCC unroll 24
    for (int jj = 0; jj < UR; ++jj) acc[ii][jj] = in_block0 == 0 ? VZero() : VLoad(o + jj * kB);
  }
  const std::size_t weight_block_floats = b.weight_block();
  const std::size_t plane = static_cast<std::size_t>(b.padded_height) * b.padded_width * kB;
  const int kh = b.kh, kw = b.kw;
  for (int in_block = in_block0; in_block < in_block1; ++in_block) {
    const int ni = b.channels_in(in_block);
    const float* in_plane = in_image + in_block * plane;
    const float* w_block = w_b + static_cast<std::size_t>(out_block0) * weight_block_floats +
                           static_cast<std::size_t>(in_block) * kh * kw * kB * NB * kB;
    for (int ky = 0; ky < kh; ++ky) {
      const float* in_row =
          in_plane +
          (static_cast<std::size_t>(b.origin_y + STRIDE * y + ky) * b.padded_width + b.origin_x + STRIDE * x0) * kB;
      const float* w_row = w_block + static_cast<std::size_t>(ky) * kw * kB * NB * kB;
      for (int kx = 0; kx < kw; ++kx) {
        const float* in_px = in_row + kx * kB;
        const float* w_tap = w_row + kx * kB * NB * kB;
#pragma GCC unroll 2
        for (int i = 0; i < ni; ++i) {
          if constexpr (NB == 4 && UR <= 3) {
            // UR broadcast pixels + 1 weight vector at a time + 4 UR accumulators <= 16 registers
            // (the 12-accumulator tiles, and the tails of the 24-accumulator ones).
            const BVec v0 = VBroadcast(in_px + i);
            BVec v1 = v0, v2 = v0;
            if constexpr (UR > 1) v1 = VBroadcast(in_px + P + i);
            if constexpr (UR > 2) v2 = VBroadcast(in_px + 2 * P + i);
#pragma GCC unroll 4
            for (int ii = 0; ii < NB; ++ii) {
              const BVec w = VLoad(w_tap + (i * NB + ii) * kB);
              acc[ii][0] = VFmadd(v0, w, acc[ii][0]);
              if constexpr (UR > 1) acc[ii][1] = VFmadd(v1, w, acc[ii][1]);
              if constexpr (UR > 2) acc[ii][2] = VFmadd(v2, w, acc[ii][2]);
            }
          } else {
            // NB weight vectors + 1 broadcast pixel at a time + NB UR accumulators.
            BVec w[NB];
#pragma GCC unroll 4
            for (int ii = 0; ii < NB; ++ii) w[ii] = VLoad(w_tap + (i * NB + ii) * kB);
#pragma GCC unroll 24
            for (int jj = 0; jj < UR; ++jj) {
              const BVec v = VBroadcast(in_px + jj * P + i);
#pragma GCC unroll 4
              for (int ii = 0; ii < NB; ++ii) acc[ii][jj] = VFmadd(v, w[ii], acc[ii][jj]);
            }
          }
        }
      }
    }
  }
#pragma GCC unroll 4
  for (int ii = 0; ii < NB; ++ii) {
    float* o =
        out_image + ((static_cast<std::size_t>(out_block0 + ii) * b.out_height + y) * b.out_width + x0) * kB;
#pragma GCC unroll 24
    for (int jj = 0; jj < UR; ++jj) VStore(o + jj * kB, acc[ii][jj]);
  }
}

// A row's tail of r < UR pixels: the same tile with r columns.
template <int NB, int UR, int STRIDE>
void TailTile(int r, const Blocked& b, const float* in_image, const float* w_b, int out_block0, int y, int x0,
              int in_block0, int in_block1, float* out_image) {
  if constexpr (UR > 1) {
    if (r == UR - 1)
      return Tile<NB, UR - 1, STRIDE>(b, in_image, w_b, out_block0, y, x0, in_block0, in_block1, out_image);
    return TailTile<NB, UR - 1, STRIDE>(r, b, in_image, w_b, out_block0, y, x0, in_block0, in_block1, out_image);
  }
}

// All tiles of a group of NB output blocks on row y of image n.
template <int NB, int UR, int STRIDE>
void Row(const Blocked& b, const float* in_b, const float* w_b, int n, int out_block0, int y, int in_block0,
         int in_block1, float* out_b) {
  const float* in_image = in_b + n * b.in_image();
  float* out_image = out_b + n * b.out_image();
  int x0 = 0;
  for (; x0 + UR <= b.out_width; x0 += UR)
    Tile<NB, UR, STRIDE>(b, in_image, w_b, out_block0, y, x0, in_block0, in_block1, out_image);
  if (x0 < b.out_width)
    TailTile<NB, UR, STRIDE>(b.out_width - x0, b, in_image, w_b, out_block0, y, x0, in_block0, in_block1, out_image);
}

template <int STRIDE>
void RowOfGroup(int group_size, const Blocked& b, const float* in_b, const float* w_b, int n, int out_block0, int y,
                int in_block0, int in_block1, float* out_b) {
  constexpr int A = kTileAccumulators;
  if (group_size == 4)
    Row<4, A / 4, STRIDE>(b, in_b, w_b, n, out_block0, y, in_block0, in_block1, out_b);
  else if (group_size == 2)
    Row<2, A / 2, STRIDE>(b, in_b, w_b, n, out_block0, y, in_block0, in_block1, out_b);
  else
    Row<1, A, STRIDE>(b, in_b, w_b, n, out_block0, y, in_block0, in_block1, out_b);
}

}  // namespace

void BlockedCore(const Blocked& b, const float* in_b, const float* w_b, float* out_b) {
  struct Group {
    int out_block0, size;
  };
  std::vector<Group> groups;
  int out_block = 0;
  for (; out_block + 4 <= b.out_blocks; out_block += 4) groups.push_back({out_block, 4});
  for (; out_block + 2 <= b.out_blocks; out_block += 2) groups.push_back({out_block, 2});
  for (; out_block < b.out_blocks; ++out_block) groups.push_back({out_block, 1});
  const int count = static_cast<int>(groups.size());
  const std::int64_t items = static_cast<std::int64_t>(b.images) * count * b.out_height;
  // Input blocks in chunks whose weights (4 output blocks' worth) stay in L2 while every item
  // passes over them; later chunks add to the tile's partial sums in out_b. (At kB = 16 one
  // input block of a 7x7 group is 196 KB: chunks of 1, over the budget.)
  const int chunk = std::max<int>(1, static_cast<int>(kWeightChunkBytes / (4 * b.kh * b.kw * kB * kB * sizeof(float))));
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), id = omp_get_thread_num();
    // A fixed share of the items for every chunk: each output is summed by one thread, in
    // chunk order, with no barrier.
    const std::int64_t begin = items * id / nt, end = items * (id + 1) / nt;
    for (int in_block0 = 0; in_block0 < b.in_blocks; in_block0 += chunk) {
      const int in_block1 = std::min(b.in_blocks, in_block0 + chunk);
      for (std::int64_t item = begin; item < end; ++item) {
        const int y = static_cast<int>(item % b.out_height);
        const int g = static_cast<int>((item / b.out_height) % count);
        const int n = static_cast<int>(item / (static_cast<std::int64_t>(b.out_height) * count));
        const Group& gr = groups[g];
        const float* w = w_b + n * b.weight_stride;
        if (b.stride == 1)
          RowOfGroup<1>(gr.size, b, in_b, w, n, gr.out_block0, y, in_block0, in_block1, out_b);
        else
          RowOfGroup<2>(gr.size, b, in_b, w, n, gr.out_block0, y, in_block0, in_block1, out_b);
      }
    }
  }
}

namespace {

// dW tile: NOB output blocks x NI input channels (of one input block, from i0) of one tap,
// over one output row: acc[j][q] (kB output channels) += in_b(s y + ky, s x + kx)[i0 + q] g_b(y, x)
// of block out_block0 + j, for every x. NOB x NI accumulators + NOB loaded g vectors + 1 broadcast.
template <int NOB, int NI, int STRIDE>
inline void WeightRow(int wo, const float* in_px, const float* const* g_rows, float* dw_tap) {
  constexpr int P = STRIDE * kB;
  BVec acc[NOB][NI];
#pragma GCC unroll 3
  for (int j = 0; j < NOB; ++j)
#pragma GCC unroll 8
    for (int q = 0; q < NI; ++q) acc[j][q] = VLoad(dw_tap + (q * NOB + j) * kB);
  const float* g0 = g_rows[0];
  const float* g1 = NOB > 1 ? g_rows[1] : g_rows[0];
  const float* g2 = NOB > 2 ? g_rows[2] : g_rows[0];
  for (int x = 0; x < wo; ++x, in_px += P) {
    const BVec v0 = VLoad(g0 + x * kB);
    BVec v1 = v0, v2 = v0;
    if constexpr (NOB > 1) v1 = VLoad(g1 + x * kB);
    if constexpr (NOB > 2) v2 = VLoad(g2 + x * kB);
#pragma GCC unroll 8
    for (int q = 0; q < NI; ++q) {
      const BVec a = VBroadcast(in_px + q);
      acc[0][q] = VFmadd(a, v0, acc[0][q]);
      if constexpr (NOB > 1) acc[1][q] = VFmadd(a, v1, acc[1][q]);
      if constexpr (NOB > 2) acc[2][q] = VFmadd(a, v2, acc[2][q]);
    }
  }
#pragma GCC unroll 3
  for (int j = 0; j < NOB; ++j)
#pragma GCC unroll 8
    for (int q = 0; q < NI; ++q) VStore(dw_tap + (q * NOB + j) * kB, acc[j][q]);
}

// dW_b for one (group of NOB output blocks from out_block0, input block in_block) item over the
// output rows [r0, r1) of all images (row r = n out_height + y): dw_b[(out_block - out_block0)]
// [ky][kx][i][o] (the item's own scratch, NOB x k x k x kB x kB floats).
template <int NOB, int STRIDE>
void WeightItem(const Blocked& b, const Blocked& gb, int gpad, const float* in_b, const float* g_b, int out_block0,
                int in_block, std::int64_t r0, std::int64_t r1, float* dw) {
  constexpr int NI = NOB == 1 || kTileAccumulators >= 24 ? 8 : 4;  // NOB x NI <= kTileAccumulators
  const int k = b.k, ni = b.channels_in(in_block);
  const std::size_t plane = static_cast<std::size_t>(b.padded_height) * b.padded_width * kB;
  const std::size_t gplane = static_cast<std::size_t>(gb.padded_height) * gb.padded_width * kB;
  for (std::int64_t r = r0; r < r1; ++r) {
    const int n = static_cast<int>(r / b.out_height), y = static_cast<int>(r % b.out_height);
    const float* in_c = in_b + n * b.in_image() + in_block * plane;
    const float* g_image = g_b + n * gb.in_image();
    const float* g_rows[3];
    for (int j = 0; j < NOB; ++j)
      g_rows[j] =
          g_image + (out_block0 + j) * gplane + (static_cast<std::size_t>(y + gpad) * gb.padded_width + gpad) * kB;
    for (int ky = 0; ky < k; ++ky) {
      const float* in_row = in_c + static_cast<std::size_t>(STRIDE * y + ky) * b.padded_width * kB;
      for (int kx = 0; kx < k; ++kx)
        for (int i0 = 0; i0 < ni; i0 += NI) {
          // dw layout [ky][kx][i][j][o]: a tile's NOB x NI vectors at one pointer.
          float* dw_tap = dw + ((static_cast<std::size_t>(ky) * k + kx) * kB + i0) * NOB * kB;
          WeightRow<NOB, NI, STRIDE>(b.out_width, in_row + kx * kB + i0, g_rows, dw_tap);
        }
    }
  }
}

}  // namespace

void WeightGradientCore(const Conv2dShape& s, const Blocked& b, const float* in_b, const Blocked& gb, int gpad,
                        const float* g_b, float* dweight, AlignedBuffer<float>* scratch) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels;
  struct Item {
    int out_block0, size, in_block;
  };
  std::vector<Item> items;
  for (int in_block = 0; in_block < b.in_blocks; ++in_block) {
    int out_block = 0;
    for (; out_block + 3 <= b.out_blocks; out_block += 3) items.push_back({out_block, 3, in_block});
    for (; out_block + 2 <= b.out_blocks; out_block += 2) items.push_back({out_block, 2, in_block});
    for (; out_block < b.out_blocks; ++out_block) items.push_back({out_block, 1, in_block});
  }
  const std::size_t tap_floats = static_cast<std::size_t>(k) * k * kB * kB;  // per (out_block, in_block)
  const std::int64_t count = static_cast<std::int64_t>(items.size()),
                     rows = static_cast<std::int64_t>(b.images) * b.out_height;
  // Few items (few channels, e.g. 18 -> 16) would leave a thread idle: each item's rows are then
  // split into parts with their own scratch, summed in part order below. The split does not
  // depend on the thread count, so neither does the sum.
  constexpr std::int64_t kMinUnits = 16;
  const std::int64_t parts = std::clamp<std::int64_t>((kMinUnits + count - 1) / count, 1, rows);
  const std::size_t part_floats = tap_floats * b.out_blocks * b.in_blocks;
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
      float* dw =
          dw_b + q * part_floats + (static_cast<std::size_t>(it.in_block) * b.out_blocks + it.out_block0) * tap_floats;
      std::memset(dw, 0, sizeof(float) * tap_floats * it.size);
      const bool s1 = b.stride == 1;
      if (it.size == 3) {
        s1 ? WeightItem<3, 1>(b, gb, gpad, in_b, g_b, it.out_block0, it.in_block, r0, r1, dw)
           : WeightItem<3, 2>(b, gb, gpad, in_b, g_b, it.out_block0, it.in_block, r0, r1, dw);
      } else if (it.size == 2) {
        s1 ? WeightItem<2, 1>(b, gb, gpad, in_b, g_b, it.out_block0, it.in_block, r0, r1, dw)
           : WeightItem<2, 2>(b, gb, gpad, in_b, g_b, it.out_block0, it.in_block, r0, r1, dw);
      } else {
        s1 ? WeightItem<1, 1>(b, gb, gpad, in_b, g_b, it.out_block0, it.in_block, r0, r1, dw)
           : WeightItem<1, 2>(b, gb, gpad, in_b, g_b, it.out_block0, it.in_block, r0, r1, dw);
      }
    }
  }
  // dweight (Co, Ci, k, k) += the parts of dw_b: item (out_block0, size, in_block) holds
  // [ky][kx][i][j][o] for out_block0 + j.
#pragma omp parallel for schedule(static)
  for (std::int64_t t = 0; t < count; ++t) {
    const Item& it = items[t];
    const float* dw = dw_b + (static_cast<std::size_t>(it.in_block) * b.out_blocks + it.out_block0) * tap_floats;
    // Per output channel, the item's (i, ky, kx) entries are one contiguous run of dweight: the
    // scattered reads stay in the item's scratch (k x k x kB x kB floats per output block: 2.3
    // KB at kB = 8, 9 KB at 16 for 3x3; an item of 3 blocks of 5x5 or 7x7 at kB = 16 outgrows L1).
    const int ni = b.channels_in(it.in_block);
    for (int j = 0; j < it.size; ++j)
      for (int o = 0; o < kB; ++o) {
        const int oc = (it.out_block0 + j) * kB + o;
        if (oc >= Co) break;
        float* dst = dweight + (static_cast<std::size_t>(oc) * Ci + it.in_block * kB) * k * k;
        for (int i = 0; i < ni; ++i)
          for (int t2 = 0; t2 < k * k; ++t2) {
            const std::size_t at = ((static_cast<std::size_t>(t2) * kB + i) * it.size + j) * kB + o;
            float sum = 0.0f;
            for (std::int64_t q = 0; q < parts; ++q) sum += dw[q * part_floats + at];
            dst[i * k * k + t2] += sum;
          }
      }
  }
}

}  // namespace ZDEPTH_BLOCKED_NS

using ZDEPTH_BLOCKED_NS::BandFloats;
using ZDEPTH_BLOCKED_NS::Blocked;
using ZDEPTH_BLOCKED_NS::BlockedCore;
using ZDEPTH_BLOCKED_NS::Blocks;
using ZDEPTH_BLOCKED_NS::FromBlocked;
using ZDEPTH_BLOCKED_NS::kB;
using ZDEPTH_BLOCKED_NS::kWinogradBandFloats;
using ZDEPTH_BLOCKED_NS::LayerTaps;
using ZDEPTH_BLOCKED_NS::MakeBlocked;
using ZDEPTH_BLOCKED_NS::MirroredTaps;
using ZDEPTH_BLOCKED_NS::PackWeights;
using ZDEPTH_BLOCKED_NS::ToBlocked;
using ZDEPTH_BLOCKED_NS::WeightGradientCore;
using ZDEPTH_BLOCKED_NS::WinogradApplies;
using ZDEPTH_BLOCKED_NS::WinogradConvolution;
using ZDEPTH_BLOCKED_NS::WinogradWeightGradient;
using ZDEPTH_BLOCKED_NS::WinogradWeightGradientApplies;

namespace {

// Whether a pass runs Winograd: by the measured bounds (kAuto), or wherever it can (kWinograd).
bool UseWinograd(BlockedAlgorithm algorithm, bool possible, bool within_bounds) {
  return algorithm == BlockedAlgorithm::kAuto ? within_bounds : algorithm == BlockedAlgorithm::kWinograd && possible;
}

// din (+)= conv(g_b, W~) for a g_b blocked as gb (Co input blocks, padded by p).
void InputGradientCore(const Conv2dShape& s, const Blocked& gb, const float* g_b, const float* weight, float* din,
                       bool accumulate, ConvWorkspace* ws, std::size_t winograd_band_floats,
                       BlockedAlgorithm algorithm) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels;
  ws->gradient.Resize(gb.out_image() * gb.images);
  const MirroredTaps value{weight, Ci, k};
  if (UseWinograd(algorithm, WinogradApplies(s, Co, Ci, 1), WinogradApplies(s, Co, Ci))) {
    WinogradConvolution(gb, g_b, Ci, Co, value, ws->gradient.data(), ws, BandFloats(winograd_band_floats));
  } else {
    ws->packed.Resize(gb.weight_block() * gb.out_blocks);
    PackWeights(Ci, Co, gb, value, ws->packed.data());
    BlockedCore(gb, g_b, ws->packed.data(), ws->gradient.data());
  }
  FromBlocked(ws->gradient.data(), gb, Ci, s.in_height, s.in_width, nullptr, accumulate, din);
}

}  // namespace

namespace ZDEPTH_BLOCKED_API_NS {

bool BlockedConvAvailable(const Conv2dShape& s) { return s.kernel % 2 == 1; }

void BlockedConvForward(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                        ConvWorkspace* ws, std::size_t winograd_band_floats, BlockedAlgorithm algorithm) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels, H = s.in_height, W = s.in_width;
  const Blocked b = MakeBlocked(s.batch, Ci, Co, H, W, k, s.stride);
  ws->columns.Resize(b.in_image() * b.images);
  ws->packed.Resize(b.weight_block() * b.out_blocks);
  ws->staging.Resize(b.out_image() * b.images);
  ToBlocked(in, Ci, H, W, b, ws->columns.data());
  const LayerTaps value{weight, Ci, k};
  if (UseWinograd(algorithm, WinogradApplies(s, Ci, Co, 1), WinogradApplies(s, Ci, Co))) {
    WinogradConvolution(b, ws->columns.data(), Co, Ci, value, ws->staging.data(), ws,
                        BandFloats(winograd_band_floats));
  } else {
    PackWeights(Co, Ci, b, value, ws->packed.data());
    BlockedCore(b, ws->columns.data(), ws->packed.data(), ws->staging.data());
  }
  FromBlocked(ws->staging.data(), b, Co, b.out_height, b.out_width, bias, false, out, s.activation,
              static_cast<float>(s.activation_scale));
}

void BlockedConvWeightGradient(const Conv2dShape& s, const float* in, const float* g, float* dweight,
                               ConvWorkspace* ws, BlockedAlgorithm algorithm) {
  const Blocked b = MakeBlocked(s.batch, s.in_channels, s.out_channels, s.in_height, s.in_width, s.kernel, s.stride);
  // g, no padding.
  const Blocked gb = MakeBlocked(s.batch, s.out_channels, s.out_channels, b.out_height, b.out_width, 1, 1);
  ws->columns.Resize(b.in_image() * b.images);
  ws->staging.Resize(gb.in_image() * gb.images);
  ToBlocked(in, s.in_channels, s.in_height, s.in_width, b, ws->columns.data());
  ToBlocked(g, s.out_channels, b.out_height, b.out_width, gb, ws->staging.data());
  if (UseWinograd(algorithm, WinogradApplies(s, s.in_channels, s.out_channels, 1), WinogradWeightGradientApplies(s)))
    WinogradWeightGradient(s, b, ws->columns.data(), gb, 0, ws->staging.data(), dweight, ws, kWinogradBandFloats);
  else
    WeightGradientCore(s, b, ws->columns.data(), gb, 0, ws->staging.data(), dweight, &ws->packed);
}

void BlockedConvInputGradient(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                              ConvWorkspace* ws, std::size_t winograd_band_floats, BlockedAlgorithm algorithm) {
  // din = conv(g, W~): Co -> Ci channels, the taps mirrored (stride 1 only).
  const Blocked gb = MakeBlocked(s.batch, s.out_channels, s.in_channels, s.in_height, s.in_width, s.kernel, 1);
  ws->staging.Resize(gb.in_image() * gb.images);
  ToBlocked(g, s.out_channels, s.in_height, s.in_width, gb, ws->staging.data());
  InputGradientCore(s, gb, ws->staging.data(), weight, din, accumulate, ws, winograd_band_floats, algorithm);
}

void BlockedConvInputGradientStride2(const Conv2dShape& s, const float* weight, const float* g, float* din,
                                     bool accumulate, ConvWorkspace* ws) {
  const int k = s.kernel, p = (k - 1) / 2, Ci = s.in_channels, Co = s.out_channels;
  const int H = s.in_height, W = s.in_width, Ho = s.out_height(), Wo = s.out_width();
  // g padded by p: every phase offset |(r + p - k') / 2| <= (p + 1) / 2 <= p.
  const Blocked gb = MakeBlocked(s.batch, Co, Ci, Ho, Wo, k, 1);
  ws->staging.Resize(gb.in_image() * gb.images);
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
    const int phase_height = (H - ry + 1) / 2, phase_width = (W - rx + 1) / 2;
    if (phase_height <= 0 || phase_width <= 0) continue;
    // Phase rows (n, input block, a), the block's channels innermost: a blocked row is read
    // from L1 by its kB channels.
    const int din_blocks = Blocks(Ci);
    auto each_pixel = [&](auto&& f) {
#pragma omp parallel for schedule(static)
      for (std::int64_t row = 0; row < static_cast<std::int64_t>(s.batch) * din_blocks * phase_height; ++row) {
        const int a = static_cast<int>(row % phase_height);
        const int din_block = static_cast<int>((row / phase_height) % din_blocks);
        const int n = static_cast<int>(row / (static_cast<std::int64_t>(phase_height) * din_blocks));
        for (int i = din_block * kB; i < std::min(Ci, (din_block + 1) * kB); ++i)
          f(n, i, a, din + ((static_cast<std::size_t>(n) * Ci + i) * H + 2 * a + ry) * W + rx);
      }
    };
    if (nty == 0 || ntx == 0) {  // no tap reaches this phase (k = 1)
      if (!accumulate)
        each_pixel([&](int, int, int, float* dst) {
          for (int b = 0; b < phase_width; ++b) dst[2 * b] = 0.0f;
        });
      continue;
    }
    Blocked bp = gb;
    bp.kh = nty;
    bp.kw = ntx;
    bp.out_height = phase_height;
    bp.out_width = phase_width;
    bp.origin_y = p + (ry + p - ky_of[0]) / 2;
    bp.origin_x = p + (rx + p - kx_of[0]) / 2;
    ws->packed.Resize(bp.weight_block() * bp.out_blocks);
    ws->gradient.Resize(bp.out_image() * bp.images);
    PackWeights(Ci, Co, bp,
                [&](int i, int o, int t, int u) {
                  return weight[((static_cast<std::size_t>(o) * Ci + i) * k + ky_of[t]) * k + kx_of[u]];
                },
                ws->packed.data());
    BlockedCore(bp, ws->staging.data(), ws->packed.data(), ws->gradient.data());
    const float* out_b = ws->gradient.data();
    each_pixel([&](int n, int i, int a, float* dst) {
      const float* src = out_b + n * bp.out_image() +
                         ((static_cast<std::size_t>(i / kB) * bp.out_height + a) * bp.out_width) * kB + i % kB;
      if (accumulate) {
        for (int b = 0; b < phase_width; ++b) dst[2 * b] += src[static_cast<std::size_t>(b) * kB];
      } else {
        for (int b = 0; b < phase_width; ++b) dst[2 * b] = src[static_cast<std::size_t>(b) * kB];
      }
    });
  }
}

void BlockedConvBackward(const Conv2dShape& s, const float* in, const float* weight, const float* g, float* din,
                         bool accumulate, float* dweight, ConvWorkspace* ws, std::size_t winograd_band_floats,
                         BlockedAlgorithm dw_algorithm, BlockedAlgorithm din_algorithm) {
  const int k = s.kernel, Ci = s.in_channels, Co = s.out_channels, H = s.in_height, W = s.in_width;
  // g blocked once, padded for dL/din's taps; dW reads it at the offset p.
  const Blocked gb = MakeBlocked(s.batch, Co, Ci, H, W, k, 1);
  const Blocked b = MakeBlocked(s.batch, Ci, Co, H, W, k, 1);
  ws->columns.Resize(b.in_image() * b.images);
  ws->staging.Resize(gb.in_image() * gb.images);
  ToBlocked(in, Ci, H, W, b, ws->columns.data());
  ToBlocked(g, Co, H, W, gb, ws->staging.data());
  if (UseWinograd(dw_algorithm, WinogradApplies(s, Ci, Co, 1), WinogradWeightGradientApplies(s)))
    WinogradWeightGradient(s, b, ws->columns.data(), gb, (k - 1) / 2, ws->staging.data(), dweight, ws,
                           BandFloats(winograd_band_floats));
  else
    WeightGradientCore(s, b, ws->columns.data(), gb, (k - 1) / 2, ws->staging.data(), dweight, &ws->packed);
  InputGradientCore(s, gb, ws->staging.data(), weight, din, accumulate, ws, winograd_band_floats, din_algorithm);
}

}  // namespace ZDEPTH_BLOCKED_API_NS

#else  // not built: stubs, never routed to (Available is false)

namespace ZDEPTH_BLOCKED_API_NS {

bool BlockedConvAvailable(const Conv2dShape&) { return false; }
void BlockedConvForward(const Conv2dShape&, const float*, const float*, const float*, float*, ConvWorkspace*,
                        std::size_t, BlockedAlgorithm) {}
void BlockedConvInputGradient(const Conv2dShape&, const float*, const float*, float*, bool, ConvWorkspace*,
                              std::size_t, BlockedAlgorithm) {}
void BlockedConvWeightGradient(const Conv2dShape&, const float*, const float*, float*, ConvWorkspace*,
                               BlockedAlgorithm) {}
void BlockedConvBackward(const Conv2dShape&, const float*, const float*, const float*, float*, bool, float*,
                         ConvWorkspace*, std::size_t, BlockedAlgorithm, BlockedAlgorithm) {}
void BlockedConvInputGradientStride2(const Conv2dShape&, const float*, const float*, float*, bool, ConvWorkspace*) {}

}  // namespace ZDEPTH_BLOCKED_API_NS

#endif

}  // namespace zdepth::nn
