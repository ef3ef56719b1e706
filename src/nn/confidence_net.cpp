#include "src/nn/confidence_net.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "src/nn/upsample.h"

namespace zdepth::nn {

namespace {
template <typename T>
void Define(ConvLayer<T>* layer, const std::string& name, int in, int out, int k, int stride, Activation act,
            ParameterSet<T>* params) {
  layer->name = name;
  layer->in_channels = in;
  layer->out_channels = out;
  layer->kernel = k;
  layer->stride = stride;
  layer->activation = act;
  layer->activation_scale = 1.0;
  layer->Register(params);
}
}  // namespace

template <typename T>
ConfidenceNet<T>::ConfidenceNet(const ConfidenceNetConfig& config) : config_(config) {
  const auto& ek = config_.encoder_kernels;
  const auto& ec = config_.encoder_channels;
  const auto& dc = config_.decoder_channels;
  for (int i = 0; i < kBlocks; ++i) {
    const std::string block = "conf.enc" + std::to_string(i + 1);
    Define(&enc_a_[i], block + "a", i == 0 ? config_.in_channels : ec[i - 1], ec[i], ek[i], 2, Activation::kElu,
           &params_);
    Define(&enc_b_[i], block + "b", ec[i], ec[i], ek[i], 1, Activation::kElu, &params_);
  }
  for (int d = 0; d < kBlocks; ++d)
    Define(&upconv_[d], "conf.upconv" + std::to_string(kBlocks - d), d == 0 ? ec[kBlocks - 1] : dc[d - 1], dc[d], 3, 1,
           Activation::kElu, &params_);
  Define(&head_, std::string("conf.head"), dc[kBlocks - 1], 1, 3, 1, Activation::kSigmoid, &params_);
  params_.Allocate();
}

template <typename T>
void ConfidenceNet<T>::Reshape(int batch, int height, int width) {
  if (batch == batch_ && height == height_ && width == width_) return;
  batch_ = batch;
  height_ = height;
  width_ = width;
  input_.Reshape({batch, config_.in_channels, height, width});
  int h = height, w = width;
  for (int i = 0; i < kBlocks; ++i) {
    enc_a_[i].Reshape(batch, h, w);
    h = enc_a_[i].shape.out_height();
    w = enc_a_[i].shape.out_width();
    enc_b_[i].Reshape(batch, h, w);
  }
  int c = config_.encoder_channels[kBlocks - 1];
  for (int d = 0; d < kBlocks; ++d) {
    h *= 2;
    w *= 2;
    up_in_[d].Reshape({batch, c, h, w});
    d_up_in_[d].Reshape({batch, c, h, w});
    upconv_[d].Reshape(batch, h, w);
    c = upconv_[d].out_channels;
  }
  head_.Reshape(batch, h, w);
}

template <typename T>
void ConfidenceNet<T>::Forward(const T* input, int batch, int height, int width) {
  CheckNetworkInput(batch, height, width, 32, "ConfidenceNet");
  Reshape(batch, height, width);
  std::memcpy(input_.data(), input, input_.count() * sizeof(T));
  const T* x = input_.data();
  for (int i = 0; i < kBlocks; ++i) {
    profiler_.Time(enc_a_[i].name, false, enc_a_[i].macs(), [&] { enc_a_[i].Forward(x, params_, &workspace_); });
    profiler_.Time(enc_b_[i].name, false, enc_b_[i].macs(),
                   [&] { enc_b_[i].Forward(enc_a_[i].out.data(), params_, &workspace_); });
    x = enc_b_[i].out.data();
  }
  const TensorShape* xs = &enc_b_[kBlocks - 1].out.shape;
  for (int d = 0; d < kBlocks; ++d) {
    profiler_.Time("conf.upsample", false, 0.0, [&] {
      Upsample2xForward(x, up_in_[d].data(), static_cast<std::size_t>(xs->n) * xs->c, xs->h, xs->w);
    });
    profiler_.Time(upconv_[d].name, false, upconv_[d].macs(),
                   [&] { upconv_[d].Forward(up_in_[d].data(), params_, &workspace_); });
    x = upconv_[d].out.data();
    xs = &upconv_[d].out.shape;
  }
  profiler_.Time(head_.name, false, head_.macs(), [&] { head_.Forward(x, params_, &workspace_); });
}

template <typename T>
void ConfidenceNet<T>::Backward() {
  if (batch_ == 0) throw std::logic_error("ConfidenceNet::Backward before Forward");
  profiler_.Time(head_.name, true, head_.macs(), [&] {
    head_.Backward(upconv_[kBlocks - 1].out.data(), upconv_[kBlocks - 1].grad.data(), false, &params_, &workspace_);
  });
  for (int d = kBlocks - 1; d >= 0; --d) {
    profiler_.Time(upconv_[d].name, true, upconv_[d].macs(), [&] {
      upconv_[d].Backward(up_in_[d].data(), d_up_in_[d].data(), false, &params_, &workspace_);
    });
    Tensor<T>& below = d == 0 ? enc_b_[kBlocks - 1].grad : upconv_[d - 1].grad;
    const TensorShape& bs = below.shape;
    profiler_.Time("conf.upsample", true, 0.0, [&] {
      Upsample2xBackward(d_up_in_[d].data(), below.data(), static_cast<std::size_t>(bs.n) * bs.c, bs.h, bs.w, false);
    });
  }
  for (int i = kBlocks - 1; i >= 0; --i) {
    profiler_.Time(enc_b_[i].name, true, enc_b_[i].macs(), [&] {
      enc_b_[i].Backward(enc_a_[i].out.data(), enc_a_[i].grad.data(), false, &params_, &workspace_);
    });
    profiler_.Time(enc_a_[i].name, true, enc_a_[i].macs(), [&] {
      if (i == 0)
        enc_a_[i].Backward(input_.data(), nullptr, false, &params_, &workspace_);
      else
        enc_a_[i].Backward(enc_b_[i - 1].out.data(), enc_b_[i - 1].grad.data(), false, &params_, &workspace_);
    });
  }
}

template <typename T>
double ConfidenceNet<T>::MacsPerImage(int height, int width) const {
  double macs = 0.0;
  int h = height, w = width;
  auto add = [&macs](const ConvLayer<T>& l, int& hh, int& ww) {
    Conv2dShape s;
    s.in_channels = l.in_channels;
    s.out_channels = l.out_channels;
    s.in_height = hh;
    s.in_width = ww;
    s.kernel = l.kernel;
    s.stride = l.stride;
    macs += s.macs();
    hh = s.out_height();
    ww = s.out_width();
  };
  for (int i = 0; i < kBlocks; ++i) {
    add(enc_a_[i], h, w);
    add(enc_b_[i], h, w);
  }
  for (int d = 0; d < kBlocks; ++d) {
    h *= 2;
    w *= 2;
    add(upconv_[d], h, w);
  }
  add(head_, h, w);
  return macs;
}

template class ConfidenceNet<float>;
template class ConfidenceNet<double>;

}  // namespace zdepth::nn
