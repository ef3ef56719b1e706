#include "src/nn/conv_layer.h"

namespace zdepth::nn {

template <typename T>
void ConvLayer<T>::Configure(const std::string& layer_name, int in, int out, int k, int s, Activation act,
                             double act_scale, ParameterSet<T>* params) {
  name = layer_name;
  in_channels = in;
  out_channels = out;
  kernel = k;
  stride = s;
  activation = act;
  activation_scale = act_scale;
  const int k2 = kernel * kernel;
  weight = params->Add(name + ".weight", {out_channels, in_channels, kernel, kernel}, in_channels * k2,
                       out_channels * k2);
  bias = params->Add(name + ".bias", {out_channels}, 0, 0);
}

template <typename T>
void ConvLayer<T>::Reshape(int batch, int height, int width) {
  shape = ShapeFor(batch, height, width);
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
  params->GradientReady(weight);
  params->GradientReady(bias);
}

template struct ConvLayer<float>;
template struct ConvLayer<double>;

}  // namespace zdepth::nn
