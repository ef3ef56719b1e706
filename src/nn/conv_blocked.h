#ifndef ZDEPTH_SRC_NN_CONV_BLOCKED_H_
#define ZDEPTH_SRC_NN_CONV_BLOCKED_H_

// Stride-1 convolution on AVX2 in a channel-blocked layout, the one oneDNN's AVX2 kernels
// use: channels in blocks of 8 innermost, so a vector holds 8 output channels of one pixel
// and every load is a whole, aligned block (no lane masks, no unaligned row loads). Per layer
// the NCHW input is copied into (N, ceil(Ci/8), H + 2p, Wt + 2p, 8) with the zero padding
// written out (the kernel then has no borders) and the weights into
// (ceil(Co/8), ceil(Ci/8), k, k, 8 ci, 8 co); the output is copied back to NCHW with bias and
// activation (or added to dL/din). A register tile holds UR pixels x NB blocks of 8 output
// channels, 12 accumulators (3 x 4, 6 x 2 or 12 x 1):
//   out_b(n, ob, y, x)[o] = sum_{ib, ky, kx, i} in_b(n, ib, y + ky, x + kx)[i] w_b(ob, ib, ky, kx, i)[o]
// Forward:     out = act(conv(in, W) + b)
// dL/din:      din (+)= conv(g, W~) with W~(i, o, ky, kx) = W(o, i, k-1-ky, k-1-kx) (stride 1,
//              odd k: the same "same" padding)
// Each output is summed by one thread in one order: results do not depend on the thread count.

#include "src/nn/conv2d.h"

namespace zdepth::nn {

// Built (AVX2 + FMA) and meant for this shape: stride 1, odd kernel.
bool BlockedConvAvailable(const Conv2dShape& s);

// Same contracts as the passes of Conv2dForward / Conv2dBackward (conv2d.h).
void BlockedConvForward(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                        ConvWorkspace* ws);
// g = dL/dpre (N, Co, H, W); din (N, Ci, H, W) overwritten or added to.
void BlockedConvInputGradient(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                              ConvWorkspace* ws);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV_BLOCKED_H_
