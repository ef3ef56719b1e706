#include "src/nn/conv2d_gemm.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "src/nn/activation.h"
#include "src/nn/sgemm.h"

namespace zdepth::nn {
namespace {

// Valid output columns x of tap offset d = kx - p: 0 <= s x + d < W.
void ValidColumns(const Conv2dShape& s, int d, int* x0, int* x1) {
  const int st = s.stride, wo = s.out_width();
  *x0 = d >= 0 ? 0 : (-d + st - 1) / st;
  *x1 = std::min(wo, (s.in_width - 1 - d) / st + 1);
  if (s.in_width - 1 - d < 0) *x1 = 0;
  *x1 = std::max(*x1, *x0);
}

// columns (Ci k^2, Ho Wo) of one image (Ci, H, W).
void Im2col(const Conv2dShape& s, const float* image, float* columns) {
  const int k = s.kernel, p = s.pad(), ho = s.out_height(), wo = s.out_width(), st = s.stride;
  const int rows = s.in_channels * k * k;
  const std::size_t plane = static_cast<std::size_t>(s.in_height) * s.in_width;
#pragma omp parallel for schedule(static) if (static_cast<std::int64_t>(rows) * ho * wo > 65536)
  for (int r = 0; r < rows; ++r) {
    const int i = r / (k * k), ky = (r / k) % k, kx = r % k;
    const float* src = image + i * plane;
    float* dst = columns + static_cast<std::size_t>(r) * ho * wo;
    int x0, x1;
    ValidColumns(s, kx - p, &x0, &x1);
    for (int y = 0; y < ho; ++y) {
      float* d = dst + static_cast<std::size_t>(y) * wo;
      const int sy = st * y + ky - p;
      if (sy < 0 || sy >= s.in_height) {
        std::memset(d, 0, sizeof(float) * wo);
        continue;
      }
      const float* row = src + static_cast<std::size_t>(sy) * s.in_width;
      const int dx = kx - p;
      for (int x = 0; x < x0; ++x) d[x] = 0.0f;
      if (st == 1) {
        if (x1 > x0) std::memcpy(d + x0, row + x0 + dx, sizeof(float) * (x1 - x0));
      } else {
        for (int x = x0; x < x1; ++x) d[x] = row[st * x + dx];
      }
      for (int x = x1; x < wo; ++x) d[x] = 0.0f;
    }
  }
}

// image (Ci, H, W) += col2im(columns); rows of one input channel go to one thread (no races).
void Col2imAdd(const Conv2dShape& s, const float* columns, float* image) {
  const int k = s.kernel, p = s.pad(), ho = s.out_height(), wo = s.out_width(), st = s.stride;
  const std::size_t plane = static_cast<std::size_t>(s.in_height) * s.in_width;
#pragma omp parallel for schedule(static) if (static_cast<std::int64_t>(s.in_channels) * k * k * ho * wo > 65536)
  for (int i = 0; i < s.in_channels; ++i) {
    float* dst = image + i * plane;
    for (int ky = 0; ky < k; ++ky)
      for (int kx = 0; kx < k; ++kx) {
        const float* src = columns + static_cast<std::size_t>((i * k + ky) * k + kx) * ho * wo;
        int x0, x1;
        ValidColumns(s, kx - p, &x0, &x1);
        for (int y = 0; y < ho; ++y) {
          const int sy = st * y + ky - p;
          if (sy < 0 || sy >= s.in_height) continue;
          float* row = dst + static_cast<std::size_t>(sy) * s.in_width;
          const float* c = src + static_cast<std::size_t>(y) * wo;
          const int dx = kx - p;
          for (int x = x0; x < x1; ++x) row[st * x + dx] += c[x];
        }
      }
  }
}

}  // namespace

void Conv2dForwardGemm(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                       ConvWorkspace* ws) {
  s.Validate();
  const int co = s.out_channels, kk = s.in_channels * s.kernel * s.kernel;
  const int pixels = s.out_height() * s.out_width();
  ws->columns.Resize(static_cast<std::size_t>(kk) * pixels);
  for (int n = 0; n < s.batch; ++n) {
    Im2col(s, in + static_cast<std::size_t>(n) * s.in_channels * s.in_height * s.in_width, ws->columns.data());
    float* o = out + static_cast<std::size_t>(n) * co * pixels;
    for (int r = 0; r < co; ++r) std::fill(o + static_cast<std::size_t>(r) * pixels, o + (r + 1) * static_cast<std::size_t>(pixels), bias[r]);
    Sgemm(co, pixels, kk, {weight, kk, false}, {ws->columns.data(), pixels, false}, o, pixels, true);
  }
  ActivationForward(s.activation, out, out, s.out_count(), static_cast<float>(s.activation_scale));
}

void Conv2dWeightGradientGemm(const Conv2dShape& s, const float* in, const float* g, float* dweight, float* dbias,
                              ConvWorkspace* ws) {
  const int co = s.out_channels, kk = s.in_channels * s.kernel * s.kernel;
  const int pixels = s.out_height() * s.out_width();
  const std::size_t in_image = static_cast<std::size_t>(s.in_channels) * s.in_height * s.in_width;
  ws->columns.Resize(static_cast<std::size_t>(kk) * pixels);
  for (int n = 0; n < s.batch; ++n) {
    const float* gn = g + static_cast<std::size_t>(n) * co * pixels;
    Im2col(s, in + n * in_image, ws->columns.data());
    // dW (Co, Ci k^2) += g (Co, P) C^T (P, Ci k^2)
    SgemmNT(co, kk, pixels, gn, pixels, ws->columns.data(), pixels, dweight, kk);
    if (dbias == nullptr) continue;
    for (int r = 0; r < co; ++r) {
      double sum = 0.0;
      const float* row = gn + static_cast<std::size_t>(r) * pixels;
      for (int q = 0; q < pixels; ++q) sum += row[q];
      dbias[r] += static_cast<float>(sum);
    }
  }
}

void Conv2dInputGradientGemm(const Conv2dShape& s, const float* weight, const float* g, float* din,
                             bool accumulate_din, ConvWorkspace* ws) {
  const int co = s.out_channels, kk = s.in_channels * s.kernel * s.kernel;
  const int pixels = s.out_height() * s.out_width();
  const std::size_t in_image = static_cast<std::size_t>(s.in_channels) * s.in_height * s.in_width;
  if (!accumulate_din) std::memset(din, 0, sizeof(float) * s.in_count());
  ws->gradient.Resize(static_cast<std::size_t>(kk) * pixels);
  for (int n = 0; n < s.batch; ++n) {
    // dC (Ci k^2, P) = W^T (Ci k^2, Co) g (Co, P)
    Sgemm(kk, pixels, co, {weight, kk, true}, {g + static_cast<std::size_t>(n) * co * pixels, pixels, false},
          ws->gradient.data(), pixels, false);
    Col2imAdd(s, ws->gradient.data(), din + n * in_image);
  }
}

void Conv2dBackwardGemm(const Conv2dShape& s, const float* in, const float* weight, const float* out, float* dout,
                        float* din, bool accumulate_din, float* dweight, float* dbias, ConvWorkspace* ws) {
  s.Validate();
  ActivationBackward(s.activation, out, dout, dout, s.out_count(), static_cast<float>(s.activation_scale));
  Conv2dWeightGradientGemm(s, in, dout, dweight, dbias, ws);
  if (din != nullptr) Conv2dInputGradientGemm(s, weight, dout, din, accumulate_din, ws);
}

}  // namespace zdepth::nn
