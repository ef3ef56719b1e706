#ifndef ZDEPTH_SRC_NN_CONV_LAYER_H_
#define ZDEPTH_SRC_NN_CONV_LAYER_H_

// One convolution of a network: its weight and bias entries in the network's ParameterSet,
// its cached output (what backward needs for the activation derivative and what the next
// layer reads) and the gradient with respect to that output.

#include <string>

#include "src/nn/conv2d.h"
#include "src/nn/parameter_set.h"
#include "src/nn/tensor.h"

namespace zdepth::nn {

template <typename T>
struct ConvLayer {
  std::string name;
  int in_channels = 0, out_channels = 0, kernel = 3, stride = 1;
  Activation activation = Activation::kElu;
  double activation_scale = 1.0;
  int weight = -1, bias = -1;  // ParameterSet indices
  Conv2dShape shape;           // for the current batch and input size
  Tensor<T> out;               // (N, out_channels, Ho, Wo)
  Tensor<T> grad;              // dL/dout, same shape (turned into dL/dpre by Backward)

  // Sets the layer's hyper-parameters and registers weight (Co, Ci, k, k), with Glorot fans
  // Ci k^2 / Co k^2, and bias (Co) in params.
  void Configure(const std::string& layer_name, int in, int out, int k, int s, Activation act, double act_scale,
                 ParameterSet<T>* params);
  // The convolution this layer applies to an input (batch, in_channels, height, width).
  Conv2dShape ShapeFor(int batch, int height, int width) const {
    return Conv2dShape::Make(batch, in_channels, height, width, out_channels, kernel, stride, activation,
                             activation_scale);
  }
  // Sizes shape, out and grad for that input.
  void Reshape(int batch, int height, int width);

  // in: (N, Ci, H, W) -> out
  void Forward(const T* in, const ParameterSet<T>& params, ConvWorkspace* ws);
  // in: the forward input; din: (N, Ci, H, W) or null, overwritten or accumulated into.
  void Backward(const T* in, T* din, bool accumulate_din, ParameterSet<T>* params, ConvWorkspace* ws);

  double macs() const { return shape.macs(); }
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV_LAYER_H_
