#ifndef ZDEPTH_SRC_NN_CONV_BLOCKED_H_
#define ZDEPTH_SRC_NN_CONV_BLOCKED_H_

// Convolution in a channel-blocked layout, the one oneDNN's AVX2 / AVX-512 kernels use:
// channels in blocks of B innermost (B = 8 in lanes8, __m256; B = 16 in lanes16, __m512), so a
// vector holds B output channels of one pixel and every load is a whole, aligned block (no
// lane masks, no unaligned row loads). Per layer the NCHW input is copied into
// (N, ceil(Ci/B), H + 2p, Wt + 2p, B) with the zero padding written out (the kernel then has
// no borders) and the weights into (ceil(Co/B), ceil(Ci/B), k, k, B ci, B co); the output is
// copied back to NCHW with bias and activation (or added to dL/din). A register tile holds UR
// pixels x NB blocks of B output channels, 12 accumulators (3 x 4, 6 x 2 or 12 x 1; a row's
// last pixels in a narrower tile; 24 on AVX-512VL builds, which have 32 vector registers):
//   out_b(n, ob, y, x)[o] = sum_{ib, ky, kx, i} in_b(n, ib, s y + ky, s x + kx)[i] w_b(ob, ib, ky, kx, i)[o]
// Forward:     out = act(conv(in, W) + b), stride 1 or 2
// dL/din:      din (+)= conv(g, W~) with W~(i, o, ky, kx) = W(o, i, k-1-ky, k-1-kx) (stride 1,
//              odd k: the same "same" padding)
// Each output is summed by one thread in one order: results do not depend on the thread count.

#include "src/nn/conv2d.h"

namespace zdepth::nn {

// How a blocked pass computes: kAuto, Winograd where its measured bounds say so
// (BlockedConvUsesWinograd, BlockedConvWeightGradientUsesWinograd), else the direct kernels;
// kDirect, always the direct kernels; kWinograd, Winograd wherever it can run
// (BlockedConvWinogradPossible), else the direct kernels. The kernel choice
// (conv_kernel_choice.h) measures direct and Winograd as two candidates.
enum class BlockedAlgorithm { kAuto, kDirect, kWinograd };

// The 8-lane passes (__m256, AVX2 + FMA builds), also under the plain names below.
namespace lanes8 {
#include "src/nn/conv_blocked_passes.inc"
}  // namespace lanes8

// The same passes on blocks of 16 channels (__m512, AVX-512F builds; elsewhere every
// lanes16::...Available is false). On CPUs whose 512-bit FMA is not split in two (Zen 5,
// Intel) they do twice the work per instruction; the kernel choice (conv_kernel_choice.h)
// measures them against the 8-lane ones.
namespace lanes16 {
#include "src/nn/conv_blocked_passes.inc"
}  // namespace lanes16

using lanes8::BlockedConvAvailable;
using lanes8::BlockedConvBackward;
using lanes8::BlockedConvForward;
using lanes8::BlockedConvInputGradient;
using lanes8::BlockedConvInputGradientStride2;
using lanes8::BlockedConvUsesWinograd;
using lanes8::BlockedConvWeightGradientUsesWinograd;
using lanes8::BlockedConvWinogradPossible;
using lanes8::BlockedConvWeightGradient;
using lanes8::BlockedUpsampledConvAvailable;
using lanes8::BlockedUpsampledConvBackward;
using lanes8::BlockedUpsampledConvForward;

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV_BLOCKED_H_
