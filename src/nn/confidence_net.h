#ifndef ZDEPTH_SRC_NN_CONFIDENCE_NET_H_
#define ZDEPTH_SRC_NN_CONFIDENCE_NET_H_

// ConfidenceNet (paper, Section 3.6): "only using first 5 conv-layer and last 5 deconv-layer
// without skip layers" of DepthNet:
//   encoder blocks i = 1..5 as DepthNet's (k 7,5,3,3,3; c 32..512; stride 2 then 1; ELU)
//   five upconvs  u = ELU(conv3x3(nearest_x2(u_prev))), channels 256, 128, 64, 32, 16
//   head          P = sigmoid(conv3x3(u)), 1 channel at full resolution
// It regresses the confidence target 1 - L_PM(x, y) (Eq. 8-9).
// Shapes: input (N, in_channels, H, W) with H and W multiples of 32; output (N, 1, H, W).

#include <array>
#include <cstddef>

#include "src/nn/conv2d.h"
#include "src/nn/conv_layer.h"
#include "src/nn/encoder.h"
#include "src/nn/upconv.h"
#include "src/nn/layer_profiler.h"
#include "src/nn/network_config.h"
#include "src/nn/parameter_set.h"
#include "src/nn/tensor.h"

namespace zdepth::nn {

template <typename T>
class ConfidenceNet {
 public:
  static constexpr int kBlocks = 5;

  explicit ConfidenceNet(const ConfidenceNetConfig& config = ConfidenceNetConfig::Paper());

  const ConfidenceNetConfig& config() const { return config_; }
  ParameterSet<T>& parameters() { return params_; }
  const ParameterSet<T>& parameters() const { return params_; }

  // input (batch, in_channels, height, width), copied; sides multiples of 32.
  void Forward(const T* input, int batch, int height, int width);
  const Tensor<T>& confidence() const { return head_.out; }   // (N, 1, H, W) in (0, 1)
  Tensor<T>& confidence_gradient() { return head_.grad; }     // dL/dP, written by the caller
  void Backward();

  double MacsPerImage(int height, int width) const;
  std::size_t parameter_count() const { return params_.size(); }
  LayerProfiler& profiler() { return profiler_; }

 private:
  void Reshape(int batch, int height, int width);

  ConfidenceNetConfig config_;
  ParameterSet<T> params_;
  Encoder<T, kBlocks> encoder_;
  std::array<UpConv<T>, kBlocks> upconv_;
  ConvLayer<T> head_;
  Tensor<T> input_;
  int batch_ = 0, height_ = 0, width_ = 0;
  ConvWorkspace workspace_;
  LayerProfiler profiler_;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONFIDENCE_NET_H_
