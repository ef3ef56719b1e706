#include "src/nn/confidence_net.h"

#include <cstring>
#include <stdexcept>
#include <string>


namespace zdepth::nn {

template <typename T>
ConfidenceNet<T>::ConfidenceNet(const ConfidenceNetConfig& config) : config_(config) {
  const auto& ec = config_.encoder_channels;
  const auto& dc = config_.decoder_channels;
  encoder_.Define("conf.enc", config_.in_channels, config_.encoder_kernels, ec, &params_);
  for (int d = 0; d < kBlocks; ++d)
    upconv_[d].Define("conf.upconv" + std::to_string(kBlocks - d), d == 0 ? ec[kBlocks - 1] : dc[d - 1], dc[d],
                      &params_);
  head_.Configure("conf.head", dc[kBlocks - 1], 1, 3, 1, Activation::kSigmoid, 1.0, &params_);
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
  encoder_.Reshape(batch, &h, &w);
  for (int d = 0; d < kBlocks; ++d) {
    upconv_[d].Reshape(batch, h, w);
    h *= 2;
    w *= 2;
  }
  head_.Reshape(batch, h, w);
}

template <typename T>
void ConfidenceNet<T>::Forward(const T* input, int batch, int height, int width) {
  CheckNetworkInput(batch, height, width, 32, "ConfidenceNet");
  Reshape(batch, height, width);
  std::memcpy(input_.data(), input, input_.count() * sizeof(T));
  encoder_.Forward(input_.data(), params_, &workspace_, &profiler_);
  const T* x = encoder_.block(kBlocks - 1).out.data();
  for (int d = 0; d < kBlocks; ++d) {
    upconv_[d].Forward(x, params_, &workspace_, &profiler_, "conf.upsample");
    x = upconv_[d].conv.out.data();
  }
  profiler_.Time(head_.name, false, head_.macs(), [&] { head_.Forward(x, params_, &workspace_); });
}

template <typename T>
void ConfidenceNet<T>::Backward() {
  if (batch_ == 0) throw std::logic_error("ConfidenceNet::Backward before Forward");
  profiler_.Time(head_.name, true, head_.macs(), [&] {
    head_.Backward(upconv_[kBlocks - 1].conv.out.data(), upconv_[kBlocks - 1].conv.grad.data(), false, &params_,
                   &workspace_);
  });
  for (int d = kBlocks - 1; d >= 0; --d) {
    ConvLayer<T>& below = d == 0 ? encoder_.block(kBlocks - 1) : upconv_[d - 1].conv;
    upconv_[d].Backward(below.out.data(), below.grad.data(), &params_, &workspace_, &profiler_, "conf.upsample");
  }
  encoder_.Backward(input_.data(), false, &params_, &workspace_, &profiler_);
}

template <typename T>
double ConfidenceNet<T>::MacsPerImage(int height, int width) const {
  int h = height, w = width;
  double macs = encoder_.Macs(&h, &w);
  for (int d = 0; d < kBlocks; ++d) {
    macs += upconv_[d].Macs(h, w);
    h *= 2;
    w *= 2;
  }
  return macs + head_.ShapeFor(1, h, w).macs();
}

template class ConfidenceNet<float>;
template class ConfidenceNet<double>;

}  // namespace zdepth::nn
