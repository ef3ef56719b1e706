#ifndef ZDEPTH_SRC_NN_CONV2D_GEMM_H_
#define ZDEPTH_SRC_NN_CONV2D_GEMM_H_

// The float convolution of conv2d.h as im2col + our GEMM (sgemm.h): the only fast path on
// CPUs without AVX2 + FMA, and on AVX2 the one for the mid-sized layers' passes, where it
// beats the row kernels of conv_kernels.h (conv2d.cpp, RuleKernel; the formula's loops of
// conv2d_reference.h are ~100x slower, too slow to train on). Per image n, with the columns
// C_n (Ci k k, Ho Wo), C_n(i k^2 + ky k + kx, y Wo + x) = in(n, i, s y + ky - p, s x + kx - p)
// (0 outside the image) and W as the (Co, Ci k^2) matrix of its (Co, Ci, k, k) layout
// (the GEMM is sgemm.h):
//   forward   out_n = act(W C_n + b)
//   backward  g_n = dout_n * act'(out_n);  dW += g_n C_n^T;  db += g_n 1;  din_n += col2im(W^T g_n)
// Same contract as Conv2dForward / Conv2dBackward (conv2d.h); tested against the reference.

#include "src/nn/conv2d.h"

namespace zdepth::nn {

void Conv2dForwardGemm(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                       ConvWorkspace* ws);

void Conv2dBackwardGemm(const Conv2dShape& s, const float* in, const float* weight, const float* out, float* dout,
                        float* din, bool accumulate_din, float* dweight, float* dbias, ConvWorkspace* ws);

// The two halves of the backward on g = dL/dpre (the activation's derivative applied):
// dW += g C^T and, if dbias is not null, db += g 1 (summed in double per image);
// din (+)= col2im(W^T g).
void Conv2dWeightGradientGemm(const Conv2dShape& s, const float* in, const float* g, float* dweight, float* dbias,
                              ConvWorkspace* ws);
void Conv2dInputGradientGemm(const Conv2dShape& s, const float* weight, const float* g, float* din,
                             bool accumulate_din, ConvWorkspace* ws);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV2D_GEMM_H_
