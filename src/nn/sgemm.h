#ifndef ZDEPTH_SRC_NN_SGEMM_H_
#define ZDEPTH_SRC_NN_SGEMM_H_

// Single-precision GEMM for the im2col convolution (conv2d_gemm.h), row-major:
//   C (M, N) = beta C + op(A) op(B),  op(A) (M, K), op(B) (K, N),  beta in {0, 1}
// with op(X) = X or X^T. Packed panels and a 6 x 16 register tile (AVX2 + FMA where the
// build has them, else a plain loop the compiler vectorises), GotoBLAS's loop order. Eigen's
// GEMM cannot be used here: its packing stores 32-byte vectors into buffers that our pinned
// EIGEN_MAX_ALIGN_BYTES=16 (CMakeLists.txt) aligns to 16 bytes only.
//
// Each C element is summed over K in the same order whatever the thread count, so the
// results do not depend on it.

namespace zdepth::nn {

struct GemmOperand {
  const float* data = nullptr;
  int ld = 0;              // row stride of the stored matrix
  bool transposed = false; // op(X) = X^T: the stored matrix is (cols, rows) of op(X)
};

// c: (m, n) with row stride ldc; accumulate: beta = 1 (else C is overwritten).
void Sgemm(int m, int n, int k, const GemmOperand& a, const GemmOperand& b, float* c, int ldc, bool accumulate);

// C (m, n) += A B^T with A (m, k), B (n, k) both row-major along k (row strides lda, ldb):
// every element a dot product of two contiguous rows, so nothing is packed. The weight
// gradient g C^T of the convolution, whose reduction runs over all pixels.
void SgemmNT(int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc);

// C's rows x cols block at c (row stride ldc) = (add: +=) the register tile's, rows tile_stride
// apart: the GEMMs' tile store (this file's and bf16_gemm.h's).
inline void StoreTile(const float* tile, int tile_stride, int rows, int cols, bool add, float* c, int ldc) {
  for (int r = 0; r < rows; ++r) {
    float* dst = c + static_cast<long>(r) * ldc;
    const float* t = tile + r * tile_stride;
    if (add) {
      for (int q = 0; q < cols; ++q) dst[q] += t[q];
    } else {
      for (int q = 0; q < cols; ++q) dst[q] = t[q];
    }
  }
}

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_SGEMM_H_
