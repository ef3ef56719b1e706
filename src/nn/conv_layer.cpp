#include "src/nn/conv_layer.h"

namespace zdepth::nn {

template <typename T>
void ConvLayer<T>::Register(ParameterSet<T>* params) {
  const int k2 = kernel * kernel;
  weight = params->Add(name + ".weight", {out_channels, in_channels, kernel, kernel}, in_channels * k2,
                       out_channels * k2);
  bias = params->Add(name + ".bias", {out_channels}, 0, 0);
}

template <typename T>
void ConvLayer<T>::Reshape(int batch, int height, int width) {
  shape.batch = batch;
  shape.in_channels = in_channels;
  shape.in_height = height;
  shape.in_width = width;
  shape.out_channels = out_channels;
  shape.kernel = kernel;
  shape.stride = stride;
  shape.activation = activation;
  shape.activation_scale = activation_scale;
  shape.Validate();
  const TensorShape s{batch, out_channels, shape.out_height(), shape.out_width()};
  out.Reshape(s);
  grad.Reshape(s);
}

template <typename T>
void ConvLayer<T>::Forward(const T* in, const ParameterSet<T>& params, ConvWorkspace* ws) {
  Conv2dForward(shape, in, params.value(weight), params.value(bias), out.data(), ws);
}

template <typename T>
void ConvLayer<T>::Backward(const T* in, T* din, bool accumulate_din, ParameterSet<T>* params, ConvWorkspace* ws) {
  Conv2dBackward(shape, in, params->value(weight), out.data(), grad.data(), din, accumulate_din,
                 params->gradient(weight), params->gradient(bias), ws);
}

template struct ConvLayer<float>;
template struct ConvLayer<double>;

}  // namespace zdepth::nn
