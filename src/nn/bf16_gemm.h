#ifndef ZDEPTH_SRC_NN_BF16_GEMM_H_
#define ZDEPTH_SRC_NN_BF16_GEMM_H_

// The GEMM of the bf16 convolutions (conv2d_bf16.h), row-major:
//   C (m, n) = beta C + op(A) op(B),  op(A) (m, k), op(B) (k, n),  beta in {0, 1}
// with both operands rounded to bfloat16 as they are packed (bf16.h) and every product summed
// in float. The reduction runs over pairs (2q, 2q + 1) of k, as AVX512_BF16's VDPBF16PS takes
// them: C(i, j) += A(i, 2q) B(2q, j) + A(i, 2q + 1) B(2q + 1, j) (the product of two bf16 is
// exact in float; an odd k gets a zero partner). A 8 x 32 register tile of VDPBF16PS where
// Bf16Native() (conv_precision.h), else a portable loop with the same operands; GotoBLAS's loop
// order as in sgemm.h, with A packed once for the whole product (it is the small operand of
// every pass: weights, or the layer's gradient).
//
// op(B) is read through a callback, block by block, so that a convolution forms its im2col
// columns only as the GEMM packs them. Each C element is summed in the same order whatever
// the thread count, so the results do not depend on it.

#include <functional>

#include "src/nn/sgemm.h"

namespace zdepth::nn {

struct Bf16BOperand {
  // kRows: fill writes op(B)'s rows [p0, p0 + kc) x columns [j0, j0 + nc) row-major into
  // block (kc rows of nc floats); kColumns: the same block transposed (nc rows of kc floats),
  // for sources whose columns are contiguous (the im2col rows seen as op(B) = C^T).
  enum class Layout { kRows, kColumns };
  Layout layout = Layout::kRows;
  std::function<void(int p0, int kc, int j0, int nc, float* block)> fill;

  // A stored matrix, as sgemm.h's operands.
  static Bf16BOperand Matrix(const GemmOperand& b);
};

// kNative: VDPBF16PS where Bf16Native(), else the portable loop; kPortable: always the loop
// (tests compare the two).
enum class Bf16Kernel { kNative, kPortable };

// c: (m, n) with row stride ldc; accumulate: beta = 1 (else C is overwritten).
void Bf16Gemm(int m, int n, int k, const GemmOperand& a, const Bf16BOperand& b, float* c, int ldc, bool accumulate,
              Bf16Kernel kernel = Bf16Kernel::kNative);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_BF16_GEMM_H_
