#ifndef ZDEPTH_SRC_NN_CONV_KERNELS_H_
#define ZDEPTH_SRC_NN_CONV_KERNELS_H_

// The float engine behind conv2d.h: two register-tiled vector kernels that every pass of
// every convolution is expressed with (forward, dL/din, dL/dW; stride 1 and 2; wide layers
// read the tensor rows directly, coarse ones an im2col matrix seen as a 1 x 1 "convolution").
//
// RowConvolution: for output channel m, row y, column x
//   out(m, y, x) = act( [out(m, y, x)] + bias(m)
//                       + sum_{c, ty, tx} A(m, c, ty, tx) src(c, ystep y + dy[ty], x + dx[tx]) )
//   where src(c, r, j) is 0 outside rows [0, rows) and columns [0, cols[tx]). A is either the
//   row-major (m, c, ty, tx) weight tensor itself (forward) or packed in blocks of MR output
//   channels, [m / MR][c][ty][tx][MR] (transposed layouts); a register tile holds MR x L NV
//   outputs of one row (L = simd::kLanes), and the reduction runs over (c, ty, tx) in
//   cache-sized chunks.
// RowWeightGradient: dW(m, c, ty, tx) += sum_{n, y, x} g(n, m, y, x) src(n, c, ystep y + dy[ty], x + dx[tx])
//   (the same source geometry), as L-lane dot products over the row, 4 x 6 (AVX-512) or
//   2 x 6 (AVX2) at a time.
// Both take all images of a batch in one parallel region, each thread owning a fixed share
// of the outputs for the whole call: no barrier inside, and results do not depend on the
// thread count.
//
// Written once over simd.h and built for AVX-512 (16 lanes, 32 registers) or AVX2 + FMA
// (8 lanes, 16 registers: smaller tiles); without either, conv2d.h runs im2col + the
// portable GEMM (conv2d_gemm.h).

#include <cstddef>

#include "src/nn/activation.h"

namespace zdepth::nn::kernels {

constexpr int kMaxTapSide = 16;
constexpr int kMaxRowColumns = 8192;

// Rows of `images` images: element (n, c, r, j) at
// data[n * image_stride + c * channel_stride + r * row_stride + j].
struct RowSource {
  const float* data = nullptr;
  std::ptrdiff_t channel_stride = 0;
  std::ptrdiff_t row_stride = 0;
  int channels = 0;
  int rows = 0;
  std::ptrdiff_t image_stride = 0;
  int images = 1;
};

// The taps as seen from an output pixel (y, x): source row ystep * y + dy[ty] (dy monotone in
// ty), source column x + dx[tx] of the plane that starts plane_offset[tx] floats into the row
// and holds cols[tx] valid columns (stride 2 reads even/odd columns from separate planes).
struct TapGrid {
  int ty = 1, tx = 1, ystep = 1;
  int dy[kMaxTapSide] = {};
  int dx[kMaxTapSide] = {};
  std::ptrdiff_t plane_offset[kMaxTapSide] = {};
  int cols[kMaxTapSide] = {};
  int taps() const { return ty * tx; }
};

// Output rows: element (n, m, y, x) at data[n * image_stride + m * channel_stride + y * row_stride + x]
// for the source's images.
struct RowTarget {
  float* data = nullptr;
  std::ptrdiff_t channel_stride = 0;
  std::ptrdiff_t row_stride = 0;
  int channels = 0;
  int rows = 0;
  int cols = 0;
  std::ptrdiff_t image_stride = 0;
};

// MR output channels x simd::kLanes NV columns per register tile.
struct TileShape {
  int mr = 6;
  int nv = 4;
};
TileShape ChooseTile(int out_channels, int cols);

inline std::size_t PackedSize(int m, int c, int taps, int mr) {
  return static_cast<std::size_t>((m + mr - 1) / mr) * c * taps * mr;
}

// packed[(mb * c + i) * taps + t][r] = value(mb * mr + r, i, t), zero for rows >= m.
template <typename F>
void PackA(int m, int c, int taps, int mr, F&& value, float* packed) {
  const int blocks = (m + mr - 1) / mr;
#pragma omp parallel for schedule(static) if (static_cast<long>(m) * c * taps > 65536)
  for (int mb = 0; mb < blocks; ++mb)
    for (int i = 0; i < c; ++i)
      for (int t = 0; t < taps; ++t) {
        float* dst = packed + ((static_cast<std::size_t>(mb) * c + i) * taps + t) * mr;
        for (int r = 0; r < mr; ++r) {
          const int row = mb * mr + r;
          dst[r] = row < m ? value(row, i, t) : 0.0f;
        }
      }
}

// The A operand: packed by PackA for the tile's MR, or read in place with A(m, j) at
// data[m * row_stride + j * column_stride], j = c * taps + t (the forward's weight tensor is
// row_stride = c * taps, column_stride = 1; the im2col path's W^T is row_stride 1,
// column_stride = K).
struct AOperand {
  const float* data = nullptr;
  bool packed = true;
  std::ptrdiff_t row_stride = 0, column_stride = 1;
  static AOperand Packed(const float* data) { return {data, true, 0, 1}; }
  static AOperand Strided(const float* data, std::ptrdiff_t row_stride, std::ptrdiff_t column_stride) {
    return {data, false, row_stride, column_stride};
  }
};

void RowConvolution(const RowSource& src, const TapGrid& taps, const AOperand& a, TileShape tile, const float* bias,
                    Activation act, float act_scale, bool accumulate, const RowTarget& out);

// g: (src.images, m, rows, cols) contiguous; dweight: [m][src.channels][taps] accumulated into,
// summed over the images.
void RowWeightGradient(const RowSource& src, const TapGrid& taps, const float* g, int m, int rows, int cols,
                       float* dweight);

}  // namespace zdepth::nn::kernels

#endif  // ZDEPTH_SRC_NN_CONV_KERNELS_H_
