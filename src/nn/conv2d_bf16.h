#ifndef ZDEPTH_SRC_NN_CONV2D_BF16_H_
#define ZDEPTH_SRC_NN_CONV2D_BF16_H_

// The float convolution of conv2d.h with bfloat16 operands and float sums, the passes that
// Conv2dForward / Conv2dBackward run under ConvPrecision::kBf16 (conv_precision.h). With all
// images' pixels as the columns, P = N Ho Wo, K = Ci k^2, C the im2col matrix (K, P) of
// conv2d_gemm.h and W the (Co, K) matrix of the weights (the GEMM is bf16_gemm.h):
//   forward   out = act(W C + b)                 A = W,    B = C
//   dW        dW += g C^T                        A = g,    B = C^T
//   dL/din    din (+)= col2im(W^T g)             A = W^T,  B = g   (in chunks of columns)
// where g = dL/dpre (N, Co, Ho, Wo) read as (Co, P). C is never formed whole: the GEMM fills
// it block by block from the input as it packs it. The products see the operands rounded to
// bf16 (bf16.h); the bias, the activation and every sum are float. Tested against the
// reference loops of conv2d_reference.h on operands that bf16 represents exactly.

#include "src/nn/bf16_gemm.h"
#include "src/nn/conv2d.h"

namespace zdepth::nn {

// in (N, Ci, H, W), weight (Co, Ci, k, k), bias (Co) -> out (N, Co, Ho, Wo), overwritten.
void Conv2dForwardBf16(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                       ConvWorkspace* ws, Bf16Kernel kernel = Bf16Kernel::kNative);

// Conv2dBackward's contract (conv2d.h): dout holds dL/dout on entry and dL/dpre on exit;
// dweight, dbias accumulated into; din null, overwritten or (accumulate_din) added to.
void Conv2dBackwardBf16(const Conv2dShape& s, const float* in, const float* weight, const float* out, float* dout,
                        float* din, bool accumulate_din, float* dweight, float* dbias, ConvWorkspace* ws,
                        Bf16Kernel kernel = Bf16Kernel::kNative);

// The two products of the backward on g = dL/dpre: dW += g C^T; din (+)= col2im(W^T g).
void Conv2dWeightGradientBf16(const Conv2dShape& s, const float* in, const float* g, float* dweight,
                              ConvWorkspace* ws, Bf16Kernel kernel = Bf16Kernel::kNative);
// chunk_columns: pixels per W^T g product (tests); 0: as many as K x columns within 64 MB.
void Conv2dInputGradientBf16(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                             ConvWorkspace* ws, Bf16Kernel kernel = Bf16Kernel::kNative, int chunk_columns = 0);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV2D_BF16_H_
