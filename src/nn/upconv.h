#ifndef ZDEPTH_SRC_NN_UPCONV_H_
#define ZDEPTH_SRC_NN_UPCONV_H_

// The decoder's "upconv" (paper, Fig. "network1": deConv; here nearest x2 upsampling and a
// 3 x 3 convolution with ELU, as Godard et al.'s code):
//   u = ELU(conv3x3(nearest_x2(x)))      x (N, C, h, w) -> up_in (N, C, 2h, 2w) -> u (N, C', 2h, 2w)
// Shared by DepthNet (7 of them) and ConfidenceNet (5). Where the float convolution has a pass
// fused with the upsampling (conv2d.h, Conv2dUpsampledFused) it reads x itself and up_in is
// never formed; otherwise up_in is cached for the backward.

#include <string>
#include <type_traits>

#include "src/nn/conv_layer.h"
#include "src/nn/layer_profiler.h"
#include "src/nn/upsample.h"

namespace zdepth::nn {

template <typename T>
struct UpConv {
  ConvLayer<T> conv;
  Tensor<T> up_in, d_up_in;  // (N, C, 2h, 2w); empty when fused
  bool fused = false;        // conv reads x through Conv2dUpsampledForward / Backward

  static bool Fusable(const Conv2dShape& s) {
    if constexpr (std::is_same_v<T, float>) return Conv2dUpsampledFused(s);
    return false;
  }

  void Define(const std::string& name, int in_channels, int out_channels, ParameterSet<T>* params) {
    conv.Configure(name, in_channels, out_channels, 3, 1, Activation::kElu, 1.0, params);
  }
  // For an input (batch, in_channels, h, w).
  void Reshape(int batch, int h, int w) {
    conv.Reshape(batch, 2 * h, 2 * w);
    fused = Fusable(conv.shape);
    const TensorShape up = fused ? TensorShape{0, conv.in_channels, 2 * h, 2 * w}
                                 : TensorShape{batch, conv.in_channels, 2 * h, 2 * w};
    up_in.Reshape(up);
    d_up_in.Reshape(up);
  }
  double Macs(int h, int w) const { return conv.ShapeFor(1, 2 * h, 2 * w).macs(); }

  // x: (N, C, h, w) -> conv.out
  void Forward(const T* x, const ParameterSet<T>& params, ConvWorkspace* ws, LayerProfiler* profiler,
               const std::string& upsample_name) {
    if constexpr (std::is_same_v<T, float>) {
      if (fused) {
        profiler->Time(conv.name, false, conv.macs(), [&] {
          Conv2dUpsampledForward(conv.shape, x, params.value(conv.weight), params.value(conv.bias), conv.out.data(), ws);
        });
        return;
      }
    }
    const TensorShape& s = up_in.shape;
    profiler->Time(upsample_name, false, 0.0,
                   [&] { Upsample2xForward(x, up_in.data(), static_cast<std::size_t>(s.n) * s.c, s.h / 2, s.w / 2); });
    profiler->Time(conv.name, false, conv.macs(), [&] { conv.Forward(up_in.data(), params, ws); });
  }

  // x: the forward's input; conv.grad holds dL/du on entry; dx (N, C, h, w) is overwritten with
  // dL/dx.
  void Backward(const T* x, T* dx, ParameterSet<T>* params, ConvWorkspace* ws, LayerProfiler* profiler,
                const std::string& upsample_name) {
    if constexpr (std::is_same_v<T, float>) {
      if (fused) {
        profiler->Time(conv.name, true, conv.macs(), [&] {
          Conv2dUpsampledBackward(conv.shape, x, params->value(conv.weight), conv.out.data(), conv.grad.data(), dx,
                                  false, params->gradient(conv.weight), params->gradient(conv.bias), ws);
          params->GradientReady(conv.weight);
          params->GradientReady(conv.bias);
        });
        return;
      }
    }
    (void)x;
    profiler->Time(conv.name, true, conv.macs(),
                   [&] { conv.Backward(up_in.data(), d_up_in.data(), false, params, ws); });
    const TensorShape& s = up_in.shape;
    profiler->Time(upsample_name, true, 0.0, [&] {
      Upsample2xBackward(d_up_in.data(), dx, static_cast<std::size_t>(s.n) * s.c, s.h / 2, s.w / 2, false);
    });
  }

  std::size_t allocations() const {
    return up_in.buffer.allocations() + d_up_in.buffer.allocations() + conv.out.buffer.allocations() +
           conv.grad.buffer.allocations();
  }
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_UPCONV_H_
