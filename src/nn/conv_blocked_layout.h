#ifndef ZDEPTH_SRC_NN_CONV_BLOCKED_LAYOUT_H_
#define ZDEPTH_SRC_NN_CONV_BLOCKED_LAYOUT_H_

// Private to the channel-blocked convolution of conv_blocked.h, which is split by algorithm:
//   conv_blocked_layout.cpp   the blocked layout: NCHW <-> blocked copies
//   conv_blocked_direct.cpp   the direct blocked convolution (register tiles: forward, dL/din
//                             including stride 2, dW) and the passes of conv_blocked.h, which
//                             choose between it and Winograd
//   conv_winograd.cpp         Winograd F(2x2, 3x3) for the forward and dL/din, F(3x3, 2x2) for dW
//   conv_subkernels.cpp       5x5 and 7x7 as 3x3 sub-kernels: Winograd's weight transform and the
//                             sub-kernels' dW added back into the k x k taps
//   conv_upsampled_fused.cpp  the 3x3 convolution of a nearest x2 upsampling without forming it
// This header holds what more than one of them uses: the layout (Blocked), the output-block
// groups and the weight packing, the taps of a layer's weights, and the functions each file
// offers the others, in the namespace of one block width (conv_blocked_vector.h: blocked for
// kB = 8, blocked16 for kB = 16). All of it exists where ZDEPTH_BLOCKED_BUILT (AVX2 + FMA for
// 8 lanes, AVX-512F for 16) only; elsewhere the passes of conv_blocked.h are stubs (in
// conv_blocked_direct.cpp, conv_winograd.cpp and conv_upsampled_fused.cpp) and this header
// declares nothing.

#include <cstddef>
#include <cstdint>

#include "src/nn/conv2d.h"
#include "src/nn/conv_blocked_vector.h"

#if ZDEPTH_BLOCKED_BUILT

namespace zdepth::nn::ZDEPTH_BLOCKED_NS {

// ---- The blocked layout (conv_blocked_layout.cpp) ----

inline constexpr int kB = ZDEPTH_BLOCK_LANES;  // channels per block = the vector's lanes
// Accumulators per register tile: 12 of AVX2's 16 vector registers. With AVX-512VL the same
// 256-bit instructions have 32 registers, and tiles of 24 need fewer loads per FMA (4 output
// blocks: 4 weight vectors + 6 broadcasts per 24 FMAs instead of 4 + 3 per 12), which measured
// faster on Zen 4 with layer_passes_benchmark (how to run it, and the per-layer timings:
// docs/performance.md, results/benchmarks/). The 16-lane compilation has the same 32 (zmm)
// registers: 24 accumulators + at most 4 weight vectors + 1 broadcast (Tile), or 3 g vectors +
// 1 broadcast (WeightRow), fit. (It is built on AVX-512F; every AVX-512 CPU but Xeon Phi also
// has VL, so -march=native gives it 24.)
#if defined(__AVX512VL__)
inline constexpr int kTileAccumulators = 24;
#else
inline constexpr int kTileAccumulators = 12;
#endif

inline int Blocks(int channels) { return (channels + kB - 1) / kB; }

// The blocked problem: in_b (images, in_blocks, padded_height, padded_width, kB) -> out_b
// (images, out_blocks, out_height, out_width, kB), kh x kw taps at `stride`: output pixel (y, x)
// reads in_b rows origin_y + stride y + ky, columns origin_x + stride x + kx. in_b holds the
// tensor with `pad` zero rows and columns around (k = kh = kw for the square kernels).
struct Blocked {
  int images, in_blocks, out_blocks, out_height, out_width, k, padded_height, padded_width, stride;
  int kh, kw, origin_y = 0, origin_x = 0, pad;
  int last_block_channels;  // input channels in the last input block (1 to kB): dW skips the block's zero channels
  // > 0: image n convolves with the weights at w_b + n weight_stride (Winograd's 16 products).
  std::size_t weight_stride = 0;
  int channels_in(int block) const { return block == in_blocks - 1 ? last_block_channels : kB; }
  std::size_t in_image() const { return static_cast<std::size_t>(in_blocks) * padded_height * padded_width * kB; }
  std::size_t out_image() const { return static_cast<std::size_t>(out_blocks) * out_height * out_width * kB; }
  // The packed weights of one output block.
  std::size_t weight_block() const { return static_cast<std::size_t>(in_blocks) * kh * kw * kB * kB; }
};

// Input (height, width) with "same" padding p = (k-1)/2 around: padded_height = H + 2p rows
// hold every row a stride-1 or stride-2 output reads.
Blocked MakeBlocked(int batch, int in_channels, int out_channels, int height, int width, int k, int stride);

// in (N, C, H, W) NCHW -> in_b with p = (k-1)/2 zero rows/columns around (and zero channels
// past C, zero columns past W).
void ToBlocked(const float* in, int channels, int height, int width, const Blocked& b, float* in_b);

// out (N, C, H, W) from out_b: plain copy (+ bias, then act applied to the row while it is in
// L1), or added to.
void FromBlocked(const float* out_b, const Blocked& b, int channels, int height, int width, const float* bias,
                 bool accumulate, float* out, Activation act = Activation::kIdentity, float act_scale = 1.0f);

// Output blocks go in groups of 4, then 2, then 1 (a register tile covers one group); the
// group holding block out_block: its first block and its size.
inline void GroupOf(int out_block, int blocks, int* out_block0, int* group_size) {
  const int full = blocks / 4 * 4;
  if (out_block < full) {
    *out_block0 = out_block / 4 * 4;
    *group_size = 4;
  } else if (blocks - full >= 2 && out_block < full + 2) {
    *out_block0 = full;
    *group_size = 2;
  } else {
    *out_block0 = out_block;
    *group_size = 1;
  }
}

// w_b: per group (starting out_block0 * weight_block() floats in),
// [in_block][ky][kx][i][group_size][o] = value(o_channel, i_channel, ky, kx), zero past the
// channel counts: one pointer and immediate offsets reach a tile's weight vectors.
// f(out_block, i_channel, ky, kx, offset) for every run of that layout, the kB output channels
// out_block * kB + o at offset + o; output blocks split between the threads.
template <typename F>
void ForEachPackedRun(const Blocked& b, F&& f) {
#pragma omp parallel for schedule(static)
  for (int out_block = 0; out_block < b.out_blocks; ++out_block) {
    int out_block0, group_size;
    GroupOf(out_block, b.out_blocks, &out_block0, &group_size);
    for (int in_block = 0; in_block < b.in_blocks; ++in_block)
      for (int ky = 0; ky < b.kh; ++ky)
        for (int kx = 0; kx < b.kw; ++kx) {
          const std::size_t tap =
              out_block0 * b.weight_block() +
              ((static_cast<std::size_t>(in_block) * b.kh + ky) * b.kw + kx) * kB * group_size * kB +
              (out_block - out_block0) * kB;
          for (int i = 0; i < kB; ++i) f(out_block, in_block * kB + i, ky, kx, tap + i * group_size * kB);
        }
  }
}

template <typename F>
void PackWeights(int out_channels, int in_channels, const Blocked& b, F&& value, float* w_b) {
  ForEachPackedRun(b, [&](int out_block, int ic, int ky, int kx, std::size_t at) {
    for (int o = 0; o < kB; ++o) {
      const int oc = out_block * kB + o;
      w_b[at + o] = (oc < out_channels && ic < in_channels) ? value(oc, ic, ky, kx) : 0.0f;
    }
  });
}

// ---- The taps of a layer's weight W (Co, Ci, k, k), as the value(o, i, ky, kx) that
// PackWeights and the Winograd weight transform read ----

// The forward's: W(o, i, ky, kx).
struct LayerTaps {
  const float* weight;
  int in_channels, k;
  float operator()(int o, int i, int ky, int kx) const {
    return weight[((static_cast<std::size_t>(o) * in_channels + i) * k + ky) * k + kx];
  }
};

// dL/din's, from Co to Ci channels: W~(i, o, ky, kx) = W(o, i, k-1-ky, k-1-kx).
struct MirroredTaps {
  const float* weight;
  int in_channels, k;
  float operator()(int i, int o, int ky, int kx) const {
    return weight[((static_cast<std::size_t>(o) * in_channels + i) * k + (k - 1 - ky)) * k + (k - 1 - kx)];
  }
};

// ---- The direct blocked kernels (conv_blocked_direct.cpp) ----

// out_b = conv(in_b, w_b) with w_b packed by PackWeights: output blocks in groups of 4 (then 2,
// 1), items (image, group, row) split in fixed contiguous shares between the threads.
void BlockedCore(const Blocked& b, const float* in_b, const float* w_b, float* out_b);

// dweight += the blocked dW of in_b (blocked as b) and g_b (blocked as gb, its rows and
// columns offset by gpad); scratch holds the per-item partial blocks.
void WeightGradientCore(const Conv2dShape& s, const Blocked& b, const float* in_b, const Blocked& gb, int gpad,
                        const float* g_b, float* dweight, AlignedBuffer<float>* scratch);

// ---- Winograd (conv_winograd.cpp) ----

// Floats of a band's transformed tiles by default (L3-sized).
inline constexpr std::size_t kWinogradBandFloats = std::size_t{1} << 20;
inline std::size_t BandFloats(std::size_t requested) { return requested > 0 ? requested : kWinogradBandFloats; }

// Tiles of 2 x 2 outputs the forward and dL/din need to run as Winograd (conv_winograd.cpp).
inline constexpr std::int64_t kWinogradMinTiles = 32;
// Whether a 3x3, 5x5 or 7x7 stride-1 correlation from conv_in to conv_out channels (the
// layer's, or swapped for dL/din) runs as Winograd.
bool WinogradApplies(const Conv2dShape& s, int conv_in, int conv_out, std::int64_t min_tiles = kWinogradMinTiles);
// The same for dW, which needs more tiles.
bool WinogradWeightGradientApplies(const Conv2dShape& s);

// out_b (blocked as b) = the k x k "same" correlation (k = 3, 5, 7) of in_b (blocked as b,
// padded by S = (k - 1) / 2) with value(o, i, ky, kx), o < out_channels, i < in_channels; H
// and W even. band_floats bounds a band's transformed tiles (tests pass small bands to cover
// several). One overload for each of the taps above.
void WinogradConvolution(const Blocked& b, const float* in_b, int out_channels, int in_channels,
                         const LayerTaps& value, float* out_b, ConvWorkspace* ws, std::size_t band_floats);
void WinogradConvolution(const Blocked& b, const float* in_b, int out_channels, int in_channels,
                         const MirroredTaps& value, float* out_b, ConvWorkspace* ws, std::size_t band_floats);

// dweight (Co, Ci, k, k) += the k x k stride-1 dW (k = 3, 5, 7) of in_b (blocked as b, padded
// by S) and g_b (blocked as gb, offset gpad); H and W even.
void WinogradWeightGradient(const Conv2dShape& s, const Blocked& b, const float* in_b, const Blocked& gb, int gpad,
                            const float* g_b, float* dweight, ConvWorkspace* ws, std::size_t band_floats);

// ---- The sub-kernels of 5x5 and 7x7 (conv_subkernels.cpp) ----

// S: a k x k kernel (k = 2 S + 1) is S x S sub-kernels of 3 x 3.
inline int SubKernels(int k) { return (k - 1) / 2; }

// packed + xi pack_floats: the S x S-tap weights of product xi in PackWeights' layout for vb,
// tap (sa, sb) = (G g G^T)[a][c] for xi = 4 a + c and g the sub-kernel (sa, sb) of value(o, i,
// ., .), zero past the channel counts; transformed and packed in one pass over the weights.
void WinogradWeights(int out_channels, int in_channels, const Blocked& vb, const LayerTaps& value, float* packed,
                     std::size_t pack_floats);
void WinogradWeights(int out_channels, int in_channels, const Blocked& vb, const MirroredTaps& value, float* packed,
                     std::size_t pack_floats);

// dweight (Co, Ci, k, k) += A^T M A of each sub-kernel, added to the taps it owns: m holds the
// 16 products' sums M_xi (Co, Ci, S, S), m_floats apart.
void AddSubKernelWeightGradients(const float* m, std::size_t m_floats, int out_channels, int in_channels, int k,
                                 float* dweight);

}  // namespace zdepth::nn::ZDEPTH_BLOCKED_NS

#endif  // ZDEPTH_BLOCKED_BUILT

#endif  // ZDEPTH_SRC_NN_CONV_BLOCKED_LAYOUT_H_
