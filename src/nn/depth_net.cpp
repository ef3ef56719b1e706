#include "src/nn/depth_net.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "src/nn/concat.h"
#include "src/nn/upsample.h"

namespace zdepth::nn {

namespace {

// Stage j = 7 - d reads the skip enc_{j-1} (j >= 2) and the upsampled disp_{j+1} (j <= 3).
int SkipBlock(int stage) { return stage >= 2 ? stage - 2 : -1; }
bool TakesDisparity(int stage) { return stage <= 3; }
bool HasHead(int stage) { return stage <= kDisparityScales; }

}  // namespace

template <typename T>
DepthNet<T>::DepthNet(const DepthNetConfig& config) : config_(config) {
  const auto& ec = config_.encoder_channels;
  const auto& dc = config_.decoder_channels;
  encoder_.Define("enc", config_.in_channels, config_.encoder_kernels, ec, &params_);
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d;
    const int skip = SkipBlock(j);
    upconv_[d].Define("upconv" + std::to_string(j), d == 0 ? ec[kEncoderBlocks - 1] : dc[d - 1], dc[d], &params_);
    iconv_[d].Configure("iconv" + std::to_string(j),
                        dc[d] + (skip >= 0 ? ec[skip] : 0) + (TakesDisparity(j) ? 2 : 0), dc[d], 3, 1,
                        Activation::kElu, 1.0, &params_);
    if (HasHead(j))
      heads_[j - 1].Configure("disp" + std::to_string(j), dc[d], 2, 3, 1, Activation::kSigmoid,
                              config_.disparity_scale, &params_);
  }
  params_.Allocate();
}

template <typename T>
void DepthNet<T>::Reshape(int batch, int height, int width) {
  if (batch == batch_ && height == height_ && width == width_) return;
  batch_ = batch;
  height_ = height;
  width_ = width;
  input_.Reshape({batch, config_.in_channels, height, width});
  int h = height, w = width;
  encoder_.Reshape(batch, &h, &w);
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d;
    upconv_[d].Reshape(batch, h, w);
    h *= 2;
    w *= 2;
    concat_[d].Reshape({batch, iconv_[d].in_channels, h, w});
    d_concat_[d].Reshape({batch, iconv_[d].in_channels, h, w});
    iconv_[d].Reshape(batch, h, w);
    if (HasHead(j)) heads_[j - 1].Reshape(batch, h, w);
    if (TakesDisparity(j)) {
      up_disp_[3 - j].Reshape({batch, 2, h, w});
      d_up_disp_[3 - j].Reshape({batch, 2, h, w});
    }
  }
}

template <typename T>
void DepthNet<T>::Forward(const T* input, int batch, int height, int width) {
  CheckNetworkInput(batch, height, width, 128, "DepthNet");
  Reshape(batch, height, width);
  std::memcpy(input_.data(), input, input_.count() * sizeof(T));
  encoder_.Forward(input_.data(), params_, &workspace_, &profiler_);
  const T* x = encoder_.block(kEncoderBlocks - 1).out.data();
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d, skip = SkipBlock(j);
    upconv_[d].Forward(x, params_, &workspace_, &profiler_, "upsample");
    const ConvLayer<T>& up = upconv_[d].conv;
    profiler_.Time("concat", false, 0.0, [&] {
      ConcatPart<const T> parts[3];
      int count = 0;
      parts[count++] = {up.out.data(), up.out_channels};
      if (skip >= 0) parts[count++] = {encoder_.block(skip).out.data(), encoder_.block(skip).out_channels};
      if (TakesDisparity(j)) parts[count++] = {up_disp_[3 - j].data(), 2};
      ConcatForward(parts, count, batch, concat_[d].shape.plane(), concat_[d].data());
    });
    profiler_.Time(iconv_[d].name, false, iconv_[d].macs(),
                   [&] { iconv_[d].Forward(concat_[d].data(), params_, &workspace_); });
    if (HasHead(j)) {
      ConvLayer<T>& head = heads_[j - 1];
      profiler_.Time(head.name, false, head.macs(), [&] { head.Forward(iconv_[d].out.data(), params_, &workspace_); });
      if (j >= 2)
        profiler_.Time("upsample", false, 0.0, [&] {
          Upsample2xForward(head.out.data(), up_disp_[4 - j].data(), static_cast<std::size_t>(batch) * 2,
                            head.out.shape.h, head.out.shape.w);
        });
    }
    x = iconv_[d].out.data();
  }
}

template <typename T>
void DepthNet<T>::Backward() {
  if (batch_ == 0) throw std::logic_error("DepthNet::Backward before Forward");
  for (int d = kEncoderBlocks - 1; d >= 0; --d) {
    const int j = kEncoderBlocks - d, skip = SkipBlock(j);
    if (HasHead(j)) {
      // x_j feeds the head and (for j >= 2) the next finer stage, whose gradient is in already.
      ConvLayer<T>& head = heads_[j - 1];
      profiler_.Time(head.name, true, head.macs(), [&] {
        head.Backward(iconv_[d].out.data(), iconv_[d].grad.data(), j >= 2, &params_, &workspace_);
      });
    }
    profiler_.Time(iconv_[d].name, true, iconv_[d].macs(), [&] {
      iconv_[d].Backward(concat_[d].data(), d_concat_[d].data(), false, &params_, &workspace_);
    });
    profiler_.Time("concat", true, 0.0, [&] {
      ConcatPart<T> parts[3];
      int count = 0;
      parts[count++] = {upconv_[d].conv.grad.data(), upconv_[d].conv.out_channels};
      // The skip's first gradient: its encoder consumer adds to it below.
      if (skip >= 0) parts[count++] = {encoder_.block(skip).grad.data(), encoder_.block(skip).out_channels};
      if (TakesDisparity(j)) parts[count++] = {d_up_disp_[3 - j].data(), 2};
      ConcatBackward(d_concat_[d].data(), batch_, concat_[d].shape.plane(), parts, count, false);
    });
    if (TakesDisparity(j)) {
      ConvLayer<T>& coarser = heads_[j];  // disp_{j+1}
      profiler_.Time("upsample", true, 0.0, [&] {
        Upsample2xBackward(d_up_disp_[3 - j].data(), coarser.grad.data(), static_cast<std::size_t>(batch_) * 2,
                           coarser.out.shape.h, coarser.out.shape.w, true);
      });
    }
    ConvLayer<T>& below = d == 0 ? encoder_.block(kEncoderBlocks - 1) : iconv_[d - 1];
    upconv_[d].Backward(below.out.data(), below.grad.data(), &params_, &workspace_, &profiler_, "upsample");
  }
  encoder_.Backward(input_.data(), true, &params_, &workspace_, &profiler_);
}

template <typename T>
double DepthNet<T>::MacsPerImage(int height, int width) const {
  int h = height, w = width;
  double macs = encoder_.Macs(&h, &w);
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d;
    macs += upconv_[d].Macs(h, w);
    h *= 2;
    w *= 2;
    macs += iconv_[d].ShapeFor(1, h, w).macs();
    if (HasHead(j)) macs += heads_[j - 1].ShapeFor(1, h, w).macs();
  }
  return macs;
}

template <typename T>
std::size_t DepthNet<T>::workspace_allocations() const {
  std::size_t n = workspace_.allocations() + input_.buffer.allocations();
  auto layer = [&n](const ConvLayer<T>& l) { n += l.out.buffer.allocations() + l.grad.buffer.allocations(); };
  encoder_.ForEachLayer(layer);
  for (const auto& u : upconv_) n += u.allocations();
  for (const auto& l : iconv_) layer(l);
  for (const auto& l : heads_) layer(l);
  for (int d = 0; d < kEncoderBlocks; ++d)
    n += concat_[d].buffer.allocations() + d_concat_[d].buffer.allocations();
  for (int u = 0; u < 3; ++u) n += up_disp_[u].buffer.allocations() + d_up_disp_[u].buffer.allocations();
  return n;
}

template class DepthNet<float>;
template class DepthNet<double>;

}  // namespace zdepth::nn
