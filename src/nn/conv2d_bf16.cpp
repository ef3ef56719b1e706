#include "src/nn/conv2d_bf16.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "src/nn/activation.h"

namespace zdepth::nn {
namespace {

// f(n, y, x, length, offset) for each run of the pixels [j0, j0 + count) that lies in one
// output row, pixel j = (n Ho + y) Wo + x; offset = the run's first j - j0.
template <typename F>
void ForEachRowRun(const Conv2dShape& s, std::int64_t j0, int count, F&& f) {
  const int Ho = s.out_height(), Wo = s.out_width();
  const std::int64_t end = j0 + count;
  for (std::int64_t j = j0; j < end;) {
    const int x = static_cast<int>(j % Wo);
    const std::int64_t row = j / Wo;
    const int y = static_cast<int>(row % Ho), n = static_cast<int>(row / Ho);
    const int length = static_cast<int>(std::min<std::int64_t>(Wo - x, end - j));
    f(n, y, x, length, static_cast<int>(j - j0));
    j += length;
  }
}

// block (rows, cols) = C's rows [r0, r0 + rows) x columns [c0, c0 + cols), C (K, P) the
// im2col matrix: C((i k + ky) k + kx, (n Ho + y) Wo + x) = in(n, i, s y + ky - p, s x + kx - p),
// 0 outside the image.
void FillColumns(const Conv2dShape& s, const float* in, int r0, int rows, std::int64_t c0, int cols, float* block) {
  const int k = s.kernel, pad = s.pad(), stride = s.stride, H = s.in_height, W = s.in_width;
#pragma omp parallel for schedule(static) if (static_cast<std::int64_t>(rows) * cols > 32768)
  for (int r = 0; r < rows; ++r) {
    const int row = r0 + r, i = row / (k * k), ky = (row / k) % k, kx = row % k;
    int x0, x1;
    s.ValidColumns(kx, &x0, &x1);
    float* dst = block + static_cast<std::ptrdiff_t>(r) * cols;
    ForEachRowRun(s, c0, cols, [&](int n, int y, int x, int length, int offset) {
      float* d = dst + offset;
      const int iy = stride * y + ky - pad;
      if (iy < 0 || iy >= H) {
        std::fill(d, d + length, 0.0f);
        return;
      }
      const float* src = in + ((static_cast<std::size_t>(n) * s.in_channels + i) * H + iy) * W;
      const int a = std::clamp(x0, x, x + length), b = std::clamp(x1, a, x + length);
      std::fill(d, d + (a - x), 0.0f);
      if (stride == 1) {
        std::copy(src + (a + kx - pad), src + (b + kx - pad), d + (a - x));
      } else {
        for (int c = a; c < b; ++c) d[c - x] = src[stride * c + kx - pad];
      }
      std::fill(d + (b - x), d + length, 0.0f);
    });
  }
}

// block (rows, cols) = g's rows [r0, r0 + rows) (output channels) x pixels [c0, c0 + cols),
// g (N, Co, Ho, Wo) read as (Co, P).
void FillGradientRows(const Conv2dShape& s, const float* g, int r0, int rows, std::int64_t c0, int cols,
                      float* block) {
  const std::size_t plane = static_cast<std::size_t>(s.out_height()) * s.out_width();
  const int Wo = s.out_width();
#pragma omp parallel for schedule(static) if (static_cast<std::int64_t>(rows) * cols > 32768)
  for (int r = 0; r < rows; ++r) {
    float* dst = block + static_cast<std::ptrdiff_t>(r) * cols;
    ForEachRowRun(s, c0, cols, [&](int n, int y, int x, int length, int offset) {
      const float* src = g + (static_cast<std::size_t>(n) * s.out_channels + r0 + r) * plane +
                         static_cast<std::size_t>(y) * Wo + x;
      std::copy(src, src + length, dst + offset);
    });
  }
}

// din += col2im of dcolumns (K, cols), the columns of the pixels [c0, c0 + cols). Each input
// channel belongs to one thread.
void Col2ImAdd(const Conv2dShape& s, const float* dcolumns, std::int64_t c0, int cols, float* din) {
  const int k = s.kernel, pad = s.pad(), stride = s.stride, H = s.in_height, W = s.in_width;
#pragma omp parallel for schedule(static) if (static_cast<std::int64_t>(s.in_channels) * k * k * cols > 65536)
  for (int i = 0; i < s.in_channels; ++i)
    for (int ky = 0; ky < k; ++ky)
      for (int kx = 0; kx < k; ++kx) {
        const float* src = dcolumns + static_cast<std::ptrdiff_t>((i * k + ky) * k + kx) * cols;
        int x0, x1;
        s.ValidColumns(kx, &x0, &x1);
        ForEachRowRun(s, c0, cols, [&](int n, int y, int x, int length, int offset) {
          const int iy = stride * y + ky - pad;
          if (iy < 0 || iy >= H) return;
          float* row = din + ((static_cast<std::size_t>(n) * s.in_channels + i) * H + iy) * W;
          const int a = std::clamp(x0, x, x + length), b = std::clamp(x1, a, x + length);
          for (int xx = a; xx < b; ++xx) row[stride * xx + kx - pad] += src[offset + (xx - x)];
        });
      }
}

// The columns of one dL/din product: K x this many floats (64 MB) at most, a whole number of
// the GEMM's 1024-column blocks where K allows.
int InputGradientChunk(int K, std::int64_t P) {
  const std::int64_t budget = std::max<std::int64_t>(1024, (std::int64_t{1} << 24) / std::max(K, 1) / 1024 * 1024);
  return static_cast<int>(std::min(P, budget));
}

}  // namespace

void Conv2dForwardBf16(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                       ConvWorkspace* ws, Bf16Kernel kernel) {
  s.Validate();
  const int Co = s.out_channels, K = s.in_channels * s.kernel * s.kernel;
  const std::size_t plane = static_cast<std::size_t>(s.out_height()) * s.out_width();
  const int P = static_cast<int>(s.batch * plane);
  ws->staging.Resize(static_cast<std::size_t>(Co) * P);
  Bf16BOperand columns;
  columns.fill = [&](int p0, int kc, int j0, int nc, float* block) { FillColumns(s, in, p0, kc, j0, nc, block); };
  Bf16Gemm(Co, P, K, GemmOperand{weight, K, false}, columns, ws->staging.data(), P, false, kernel);
  const float* staging = ws->staging.data();
#pragma omp parallel for collapse(2) schedule(static) if (s.out_count() > 32768)
  for (int o = 0; o < Co; ++o)
    for (int n = 0; n < s.batch; ++n) {
      const float* src = staging + static_cast<std::size_t>(o) * P + n * plane;
      float* dst = out + (static_cast<std::size_t>(n) * Co + o) * plane;
      for (std::size_t t = 0; t < plane; ++t) dst[t] = src[t] + bias[o];
    }
  ActivationForward(s.activation, out, out, s.out_count(), static_cast<float>(s.activation_scale));
}

void Conv2dWeightGradientBf16(const Conv2dShape& s, const float* in, const float* g, float* dweight,
                              ConvWorkspace* ws, Bf16Kernel kernel) {
  const int Co = s.out_channels, K = s.in_channels * s.kernel * s.kernel;
  const std::size_t plane = static_cast<std::size_t>(s.out_height()) * s.out_width();
  const int P = static_cast<int>(s.batch * plane);
  // A = g as (Co, P) rows (one image: g itself); the whole operand is packed once, so it is
  // gathered once.
  const float* rows = g;
  if (s.batch > 1) {
    ws->gradient.Resize(static_cast<std::size_t>(Co) * P);
    FillGradientRows(s, g, 0, Co, 0, P, ws->gradient.data());
    rows = ws->gradient.data();
  }
  // op(B) = C^T (P, K): its columns are C's rows, contiguous along the pixels.
  Bf16BOperand columns_t;
  columns_t.layout = Bf16BOperand::Layout::kColumns;
  columns_t.fill = [&](int p0, int kc, int j0, int nc, float* block) { FillColumns(s, in, j0, nc, p0, kc, block); };
  Bf16Gemm(Co, K, P, GemmOperand{rows, P, false}, columns_t, dweight, K, true, kernel);
}

void Conv2dInputGradientBf16(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                             ConvWorkspace* ws, Bf16Kernel kernel, int chunk_columns) {
  const int Co = s.out_channels, K = s.in_channels * s.kernel * s.kernel;
  const std::int64_t P = static_cast<std::int64_t>(s.batch) * s.out_height() * s.out_width();
  if (!accumulate) std::memset(din, 0, sizeof(float) * s.in_count());
  const int chunk = chunk_columns > 0 ? chunk_columns : InputGradientChunk(K, P);
  ws->columns.Resize(static_cast<std::size_t>(K) * chunk);
  for (std::int64_t c0 = 0; c0 < P; c0 += chunk) {
    const int cols = static_cast<int>(std::min<std::int64_t>(chunk, P - c0));
    Bf16BOperand gradient;
    gradient.fill = [&](int p0, int kc, int j0, int nc, float* block) {
      FillGradientRows(s, g, p0, kc, c0 + j0, nc, block);
    };
    // dcolumns (K, cols) = W^T (K, Co) g (Co, cols): A(i, o) = W(o, i), the weights as stored.
    Bf16Gemm(K, cols, Co, GemmOperand{weight, K, true}, gradient, ws->columns.data(), cols, false, kernel);
    Col2ImAdd(s, ws->columns.data(), c0, cols, din);
  }
}

void Conv2dBackwardBf16(const Conv2dShape& s, const float* in, const float* weight, const float* out, float* dout,
                        float* din, bool accumulate_din, float* dweight, float* dbias, ConvWorkspace* ws,
                        Bf16Kernel kernel) {
  s.Validate();
  ActivationBackward(s.activation, out, dout, dout, s.out_count(), static_cast<float>(s.activation_scale));
  const std::size_t plane = static_cast<std::size_t>(s.out_height()) * s.out_width();
  // db += g 1, each channel summed over the batch in double (as the fp32 path's
  // ActivationAndBiasBackward), then added in float.
#pragma omp parallel for schedule(static) if (s.out_count() > 32768)
  for (int o = 0; o < s.out_channels; ++o) {
    double sum = 0.0;
    for (int n = 0; n < s.batch; ++n) {
      const float* row = dout + (static_cast<std::size_t>(n) * s.out_channels + o) * plane;
      for (std::size_t t = 0; t < plane; ++t) sum += row[t];
    }
    dbias[o] += static_cast<float>(sum);
  }
  Conv2dWeightGradientBf16(s, in, dout, dweight, ws, kernel);
  if (din != nullptr) Conv2dInputGradientBf16(s, weight, dout, din, accumulate_din, ws, kernel);
}

}  // namespace zdepth::nn
