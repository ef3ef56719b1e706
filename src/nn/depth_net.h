#ifndef ZDEPTH_SRC_NN_DEPTH_NET_H_
#define ZDEPTH_SRC_NN_DEPTH_NET_H_

// DepthNet (paper, Section 3.2, Fig. "network1"; the VGG-style net of Godard et al. in the
// paper's stride order):
//   encoder block i = 1..7   enc_i = ELU(conv_k_i,s1(ELU(conv_k_i,s2(enc_{i-1}))))
//                            k = 7,5,3,3,3,3,3  c = 32,64,128,256,512,512,512; enc_0 = image
//   decoder stage j = 7..1   up_j  = ELU(conv3x3(nearest_x2(x_{j+1})))       (x_8 = enc_7)
//                            x_j   = ELU(conv3x3(concat(up_j, enc_{j-1} [j >= 2],
//                                                       nearest_x2(disp_{j+1}) [j <= 3])))
//                            channels 512,512,256,128,64,32,16
//   heads j = 4..1           disp_j = 0.3 sigmoid(conv3x3(x_j)), 2 channels
// Output scale s = j - 1 (0 = full ... 3 = 1/8): a tensor (N, 2, H >> s, W >> s); channel 0
// is the left-view disparity, channel 1 the right-view one, both as a fraction of the width
// (the loss layers multiply by W_s for pixels).
//
// Shapes: input (N, in_channels, H, W) with H and W multiples of 128 (seven halvings).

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
class DepthNet {
 public:
  explicit DepthNet(const DepthNetConfig& config = DepthNetConfig::Paper());

  const DepthNetConfig& config() const { return config_; }
  ParameterSet<T>& parameters() { return params_; }
  const ParameterSet<T>& parameters() const { return params_; }

  // input: (batch, in_channels, height, width), copied. Throws std::invalid_argument for
  // sides that are not positive multiples of 128 or a non-positive batch.
  void Forward(const T* input, int batch, int height, int width);

  // After Forward: disparity(s) = (N, 2, H >> s, W >> s). Before Backward the caller writes
  // dL/d disparity(s) into disparity_gradient(s) for every s (zero where a scale has no loss).
  const Tensor<T>& disparity(int scale) const { return heads_[scale].out; }
  Tensor<T>& disparity_gradient(int scale) { return heads_[scale].grad; }

  // Accumulates dL/dparameters into parameters().gradients().
  void Backward();

  // Forward multiply-accumulates of every convolution for one image of the given size.
  double MacsPerImage(int height, int width) const;
  std::size_t parameter_count() const { return params_.size(); }
  std::size_t workspace_allocations() const;

  LayerProfiler& profiler() { return profiler_; }

 private:
  void Reshape(int batch, int height, int width);

  DepthNetConfig config_;
  ParameterSet<T> params_;
  Encoder<T, kEncoderBlocks> encoder_;
  // Index d = 7 - j: stage j = 7 is d = 0, stage 1 is d = 6.
  std::array<UpConv<T>, kEncoderBlocks> upconv_;
  std::array<ConvLayer<T>, kEncoderBlocks> iconv_;
  std::array<ConvLayer<T>, kDisparityScales> heads_;  // index s = j - 1
  Tensor<T> input_;
  std::array<Tensor<T>, kEncoderBlocks> concat_, d_concat_;  // iconv inputs
  std::array<Tensor<T>, 3> up_disp_, d_up_disp_;             // nearest x2 of disp_{j+1}, j = 3, 2, 1
  int batch_ = 0, height_ = 0, width_ = 0;
  ConvWorkspace workspace_;
  LayerProfiler profiler_;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_DEPTH_NET_H_
