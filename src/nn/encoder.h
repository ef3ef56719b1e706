#ifndef ZDEPTH_SRC_NN_ENCODER_H_
#define ZDEPTH_SRC_NN_ENCODER_H_

// The VGG-style encoder shared by DepthNet (7 blocks) and ConfidenceNet (its first 5), in
// the paper's order (Section 3.2, Fig. "network1"):
//   block i:  a_i = ELU(conv_{k_i, stride 2}(x_{i-1})),  x_i = ELU(conv_{k_i, stride 1}(a_i))
// Shapes: x_0 (N, C_in, H, W) -> x_i (N, c_i, H / 2^i, W / 2^i).

#include <array>
#include <string>

#include "src/nn/conv_layer.h"
#include "src/nn/layer_profiler.h"
#include "src/nn/parameter_set.h"

namespace zdepth::nn {

template <typename T, int N>
struct Encoder {
  std::array<ConvLayer<T>, N> a, b;  // stride-2 and stride-1 conv of each block

  // Layers "<prefix>1a", "<prefix>1b", ...; registered block by block.
  void Define(const std::string& prefix, int in_channels, const std::array<int, N>& kernels,
              const std::array<int, N>& channels, ParameterSet<T>* params) {
    for (int i = 0; i < N; ++i) {
      const std::string block = prefix + std::to_string(i + 1);
      a[i].Configure(block + "a", i == 0 ? in_channels : channels[i - 1], channels[i], kernels[i], 2, Activation::kElu,
                     1.0, params);
      b[i].Configure(block + "b", channels[i], channels[i], kernels[i], 1, Activation::kElu, 1.0, params);
    }
  }

  // Sizes every layer for input (batch, C_in, *height, *width); returns the last block's size.
  void Reshape(int batch, int* height, int* width) {
    for (int i = 0; i < N; ++i) {
      a[i].Reshape(batch, *height, *width);
      *height = a[i].shape.out_height();
      *width = a[i].shape.out_width();
      b[i].Reshape(batch, *height, *width);
    }
  }

  // Forward MACs of one image of *height x *width; returns the output size in place.
  double Macs(int* height, int* width) const {
    double macs = 0.0;
    for (int i = 0; i < N; ++i) {
      const Conv2dShape sa = a[i].ShapeFor(1, *height, *width);
      const Conv2dShape sb = b[i].ShapeFor(1, sa.out_height(), sa.out_width());
      macs += sa.macs() + sb.macs();
      *height = sb.out_height();
      *width = sb.out_width();
    }
    return macs;
  }

  const ConvLayer<T>& block(int i) const { return b[i]; }  // x_{i+1}
  ConvLayer<T>& block(int i) { return b[i]; }

  void Forward(const T* input, const ParameterSet<T>& params, ConvWorkspace* ws, LayerProfiler* profiler) {
    const T* x = input;
    for (int i = 0; i < N; ++i) {
      profiler->Time(a[i].name, false, a[i].macs(), [&] { a[i].Forward(x, params, ws); });
      profiler->Time(b[i].name, false, b[i].macs(), [&] { b[i].Forward(a[i].out.data(), params, ws); });
      x = b[i].out.data();
    }
  }

  // On entry block(N - 1).grad holds dL/dx_N; with skips, every block(i).grad (i < N - 1)
  // also holds its decoder skip's gradient, to which the next block's dL/dx_i is added.
  void Backward(const T* input, bool skips, ParameterSet<T>* params, ConvWorkspace* ws, LayerProfiler* profiler) {
    for (int i = N - 1; i >= 0; --i) {
      profiler->Time(b[i].name, true, b[i].macs(),
                     [&] { b[i].Backward(a[i].out.data(), a[i].grad.data(), false, params, ws); });
      profiler->Time(a[i].name, true, a[i].macs(), [&] {
        if (i == 0)
          a[i].Backward(input, nullptr, false, params, ws);
        else
          a[i].Backward(b[i - 1].out.data(), b[i - 1].grad.data(), skips, params, ws);
      });
    }
  }

  template <typename F>
  void ForEachLayer(F&& f) const {
    for (int i = 0; i < N; ++i) {
      f(a[i]);
      f(b[i]);
    }
  }
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_ENCODER_H_
