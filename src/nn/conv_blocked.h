#ifndef ZDEPTH_SRC_NN_CONV_BLOCKED_H_
#define ZDEPTH_SRC_NN_CONV_BLOCKED_H_

// Convolution on AVX2 in a channel-blocked layout, the one oneDNN's AVX2 kernels
// use: channels in blocks of 8 innermost, so a vector holds 8 output channels of one pixel
// and every load is a whole, aligned block (no lane masks, no unaligned row loads). Per layer
// the NCHW input is copied into (N, ceil(Ci/8), H + 2p, Wt + 2p, 8) with the zero padding
// written out (the kernel then has no borders) and the weights into
// (ceil(Co/8), ceil(Ci/8), k, k, 8 ci, 8 co); the output is copied back to NCHW with bias and
// activation (or added to dL/din). A register tile holds UR pixels x NB blocks of 8 output
// channels, 12 accumulators (3 x 4, 6 x 2 or 12 x 1; a row's last pixels in a narrower tile;
// 24 on AVX-512VL builds, whose 256-bit instructions have 32 registers):
//   out_b(n, ob, y, x)[o] = sum_{ib, ky, kx, i} in_b(n, ib, s y + ky, s x + kx)[i] w_b(ob, ib, ky, kx, i)[o]
// Forward:     out = act(conv(in, W) + b), stride 1 or 2
// dL/din:      din (+)= conv(g, W~) with W~(i, o, ky, kx) = W(o, i, k-1-ky, k-1-kx) (stride 1,
//              odd k: the same "same" padding)
// Each output is summed by one thread in one order: results do not depend on the thread count.

#include "src/nn/conv2d.h"

namespace zdepth::nn {

// Built (AVX2 + FMA) and meant for this shape: odd kernel (the forward takes stride 1 or 2,
// dL/din stride 1).
bool BlockedConvAvailable(const Conv2dShape& s);

// Same contracts as the passes of Conv2dForward / Conv2dBackward (conv2d.h). 3x3, 5x5 and 7x7
// stride 1 with even H and W (the forward and dL/din) run as Winograd F(2x2, 3x3): 16 channel
// GEMMs on transformed 4x4 tiles (5x5 and 7x7 as 2 x 2 and 3 x 3 sub-kernels of 3x3 at even
// offsets, sharing the tiles), in bands of tile rows whose transformed tiles take at most
// winograd_band_floats floats (0: the default, L3-sized; tests pass small bands).
void BlockedConvForward(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                        ConvWorkspace* ws, std::size_t winograd_band_floats = 0);
// Whether BlockedConvForward and dW (input_gradient false) or the stride-1 dL/din (true) of s
// run as Winograd: 3x3, 5x5 or 7x7 stride 1, even H and W, >= 32 channels on both sides, >= 32
// tiles of 2 x 2 (the dW: >= 128, on AVX-512VL builds >= 256).
bool BlockedConvUsesWinograd(const Conv2dShape& s, bool input_gradient);
// Stride 1: g = dL/dpre (N, Co, H, W); din (N, Ci, H, W) overwritten or added to.
void BlockedConvInputGradient(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                              ConvWorkspace* ws, std::size_t winograd_band_floats = 0);

// dweight (Co, Ci, k, k) += sum over images and output pixels of g(o, y, x) in(i, s y + ky - p,
// s x + kx - p), stride 1 or 2; tiles of 3 output blocks x 4 input channels of one tap along
// an output row (12 accumulators), each (output blocks, input block) item owned by one thread.
// Where BlockedConvUsesWinograd(s, false) with >= 128 tiles, as Winograd F(3x3, 2x2) over the
// same 4x4 input tiles (5x5 and 7x7 by the forward's sub-kernels; here and in
// BlockedConvBackward).
void BlockedConvWeightGradient(const Conv2dShape& s, const float* in, const float* g, float* dweight,
                               ConvWorkspace* ws);

// Stride 2: dL/din as four stride-1 correlations of g with the sub-kernels of each input
// parity (ry, rx), scattered into din(2a + ry, 2b + rx); overwritten or added to.
void BlockedConvInputGradientStride2(const Conv2dShape& s, const float* weight, const float* g, float* din,
                                     bool accumulate, ConvWorkspace* ws);

// Stride 1: dW and dL/din together, with g copied into the blocked layout once.
void BlockedConvBackward(const Conv2dShape& s, const float* in, const float* weight, const float* g, float* din,
                         bool accumulate, float* dweight, ConvWorkspace* ws, std::size_t winograd_band_floats = 0);

// The 3x3 stride-1 convolution s of u = nearest_x2(x) (s.in_height = 2h, s.in_width = 2w, x
// (N, Ci, h, w)) without u: each output parity (dy, dx) is a 2 x 2 correlation of x with the
// 3 x 3 taps summed per x pixel read, 16 multiplies per 2 x 2 outputs instead of 36. Built
// (AVX2 + FMA) and meant for s: 3x3, stride 1, even sizes.
bool BlockedUpsampledConvAvailable(const Conv2dShape& s);
// out (N, Co, 2h, 2w) = act(conv(u, W) + b).
void BlockedUpsampledConvForward(const Conv2dShape& s, const float* x, const float* weight, const float* bias,
                                 float* out, ConvWorkspace* ws);
// g = dL/dpre (N, Co, 2h, 2w); dweight += dL/dW; dx (N, Ci, h, w) = dL/dx through the
// upsampling, overwritten or added to, or null.
void BlockedUpsampledConvBackward(const Conv2dShape& s, const float* x, const float* weight, const float* g,
                                  float* dx, bool accumulate, float* dweight, ConvWorkspace* ws);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV_BLOCKED_H_
