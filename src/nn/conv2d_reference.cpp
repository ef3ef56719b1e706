#include "src/nn/conv2d_reference.h"

#include <algorithm>
#include <cstdint>

namespace zdepth::nn {

template <typename T>
void Conv2dForwardReference(const Conv2dShape& s, const T* in, const T* weight, const T* bias, T* out) {
  s.Validate();
  const int Ho = s.out_height(), Wo = s.out_width(), k = s.kernel, p = s.pad();
  const int Ci = s.in_channels, Co = s.out_channels, H = s.in_height, W = s.in_width;
  for (int n = 0; n < s.batch; ++n)
    for (int o = 0; o < Co; ++o) {
      T* dst = out + (static_cast<std::size_t>(n) * Co + o) * Ho * Wo;
      for (int y = 0; y < Ho; ++y)
        for (int x = 0; x < Wo; ++x) {
          T acc = bias[o];
          // Taps inside the image: 0 <= s y + ky - p < H, 0 <= s x + kx - p < W.
          const int ky0 = std::max(0, p - s.stride * y), ky1 = std::min(k, H + p - s.stride * y);
          const int kx0 = std::max(0, p - s.stride * x), kx1 = std::min(k, W + p - s.stride * x);
          for (int i = 0; i < Ci; ++i) {
            const T* src = in + (static_cast<std::size_t>(n) * Ci + i) * H * W;
            const T* w = weight + (static_cast<std::size_t>(o) * Ci + i) * k * k;
            for (int ky = ky0; ky < ky1; ++ky) {
              const T* row = src + (s.stride * y + ky - p) * W + s.stride * x - p;
              for (int kx = kx0; kx < kx1; ++kx) acc += w[ky * k + kx] * row[kx];
            }
          }
          dst[y * Wo + x] = acc;
        }
      ActivationForward(s.activation, dst, dst, static_cast<std::size_t>(Ho) * Wo, T(s.activation_scale));
    }
}

template <typename T>
void Conv2dBackwardReference(const Conv2dShape& s, const T* in, const T* weight, const T* out, T* dout, T* din,
                             bool accumulate_din, T* dweight, T* dbias) {
  s.Validate();
  const int Ho = s.out_height(), Wo = s.out_width(), k = s.kernel, p = s.pad();
  const int Ci = s.in_channels, Co = s.out_channels, H = s.in_height, W = s.in_width;
  ActivationBackward(s.activation, out, dout, dout, s.out_count(), T(s.activation_scale));
  if (din != nullptr && !accumulate_din)
    for (std::size_t j = 0; j < s.in_count(); ++j) din[j] = T(0);
  for (int n = 0; n < s.batch; ++n)
    for (int o = 0; o < Co; ++o) {
      const T* g = dout + (static_cast<std::size_t>(n) * Co + o) * Ho * Wo;
      for (int y = 0; y < Ho; ++y)
        for (int x = 0; x < Wo; ++x) {
          const T gv = g[y * Wo + x];
          dbias[o] += gv;
          const int ky0 = std::max(0, p - s.stride * y), ky1 = std::min(k, H + p - s.stride * y);
          const int kx0 = std::max(0, p - s.stride * x), kx1 = std::min(k, W + p - s.stride * x);
          for (int i = 0; i < Ci; ++i) {
            const std::size_t plane = (static_cast<std::size_t>(n) * Ci + i) * H * W;
            const std::size_t wbase = (static_cast<std::size_t>(o) * Ci + i) * k * k;
            for (int ky = ky0; ky < ky1; ++ky) {
              const std::size_t row = plane + (s.stride * y + ky - p) * W + s.stride * x - p;
              for (int kx = kx0; kx < kx1; ++kx) {
                dweight[wbase + ky * k + kx] += gv * in[row + kx];
                if (din != nullptr) din[row + kx] += weight[wbase + ky * k + kx] * gv;
              }
            }
          }
        }
    }
}

template void Conv2dForwardReference<float>(const Conv2dShape&, const float*, const float*, const float*, float*);
template void Conv2dForwardReference<double>(const Conv2dShape&, const double*, const double*, const double*,
                                             double*);
template void Conv2dBackwardReference<float>(const Conv2dShape&, const float*, const float*, const float*, float*,
                                             float*, bool, float*, float*);
template void Conv2dBackwardReference<double>(const Conv2dShape&, const double*, const double*, const double*,
                                              double*, double*, bool, double*, double*);

}  // namespace zdepth::nn
