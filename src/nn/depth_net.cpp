#include "src/nn/depth_net.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <tuple>

#include "src/nn/concat.h"
#include "src/nn/upsample.h"

namespace zdepth::nn {

namespace {

template <typename T>
void Define(ConvLayer<T>* layer, const std::string& name, int in, int out, int k, int stride, Activation act,
            double scale, ParameterSet<T>* params) {
  layer->name = name;
  layer->in_channels = in;
  layer->out_channels = out;
  layer->kernel = k;
  layer->stride = stride;
  layer->activation = act;
  layer->activation_scale = scale;
  layer->Register(params);
}

// Stage j = 7 - d reads the skip enc_{j-1} (j >= 2) and the upsampled disp_{j+1} (j <= 3).
int SkipBlock(int stage) { return stage >= 2 ? stage - 2 : -1; }
bool TakesDisparity(int stage) { return stage <= 3; }
bool HasHead(int stage) { return stage <= kDisparityScales; }

}  // namespace

template <typename T>
DepthNet<T>::DepthNet(const DepthNetConfig& config) : config_(config) {
  const auto& ek = config_.encoder_kernels;
  const auto& ec = config_.encoder_channels;
  const auto& dc = config_.decoder_channels;
  for (int i = 0; i < kEncoderBlocks; ++i) {
    const std::string block = "enc" + std::to_string(i + 1);
    Define(&enc_a_[i], block + "a", i == 0 ? config_.in_channels : ec[i - 1], ec[i], ek[i], 2, Activation::kElu, 1.0,
           &params_);
    Define(&enc_b_[i], block + "b", ec[i], ec[i], ek[i], 1, Activation::kElu, 1.0, &params_);
  }
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d;
    const int skip = SkipBlock(j);
    Define(&upconv_[d], "upconv" + std::to_string(j), d == 0 ? ec[kEncoderBlocks - 1] : dc[d - 1], dc[d], 3, 1,
           Activation::kElu, 1.0, &params_);
    Define(&iconv_[d], "iconv" + std::to_string(j), dc[d] + (skip >= 0 ? ec[skip] : 0) + (TakesDisparity(j) ? 2 : 0),
           dc[d], 3, 1, Activation::kElu, 1.0, &params_);
    if (HasHead(j))
      Define(&heads_[j - 1], "disp" + std::to_string(j), dc[d], 2, 3, 1, Activation::kSigmoid,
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
  for (int i = 0; i < kEncoderBlocks; ++i) {
    enc_a_[i].Reshape(batch, h, w);
    h = enc_a_[i].shape.out_height();
    w = enc_a_[i].shape.out_width();
    enc_b_[i].Reshape(batch, h, w);
  }
  int c = config_.encoder_channels[kEncoderBlocks - 1];
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d;
    h *= 2;
    w *= 2;
    up_in_[d].Reshape({batch, c, h, w});
    d_up_in_[d].Reshape({batch, c, h, w});
    upconv_[d].Reshape(batch, h, w);
    concat_[d].Reshape({batch, iconv_[d].in_channels, h, w});
    d_concat_[d].Reshape({batch, iconv_[d].in_channels, h, w});
    iconv_[d].Reshape(batch, h, w);
    if (HasHead(j)) heads_[j - 1].Reshape(batch, h, w);
    if (TakesDisparity(j)) {
      up_disp_[3 - j].Reshape({batch, 2, h, w});
      d_up_disp_[3 - j].Reshape({batch, 2, h, w});
    }
    c = upconv_[d].out_channels;
  }
}

template <typename T>
void DepthNet<T>::Forward(const T* input, int batch, int height, int width) {
  CheckNetworkInput(batch, height, width, 128, "DepthNet");
  Reshape(batch, height, width);
  std::memcpy(input_.data(), input, input_.count() * sizeof(T));
  const T* x = input_.data();
  for (int i = 0; i < kEncoderBlocks; ++i) {
    profiler_.Time(enc_a_[i].name, false, enc_a_[i].macs(), [&] { enc_a_[i].Forward(x, params_, &workspace_); });
    profiler_.Time(enc_b_[i].name, false, enc_b_[i].macs(),
                   [&] { enc_b_[i].Forward(enc_a_[i].out.data(), params_, &workspace_); });
    x = enc_b_[i].out.data();
  }
  const TensorShape* xs = &enc_b_[kEncoderBlocks - 1].out.shape;
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d, skip = SkipBlock(j);
    profiler_.Time("upsample", false, 0.0, [&] {
      Upsample2xForward(x, up_in_[d].data(), static_cast<std::size_t>(xs->n) * xs->c, xs->h, xs->w);
    });
    profiler_.Time(upconv_[d].name, false, upconv_[d].macs(),
                   [&] { upconv_[d].Forward(up_in_[d].data(), params_, &workspace_); });
    profiler_.Time("concat", false, 0.0, [&] {
      ConcatPart<const T> parts[3];
      int count = 0;
      parts[count++] = {upconv_[d].out.data(), upconv_[d].out_channels};
      if (skip >= 0) parts[count++] = {enc_b_[skip].out.data(), enc_b_[skip].out_channels};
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
    xs = &iconv_[d].out.shape;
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
      parts[count++] = {upconv_[d].grad.data(), upconv_[d].out_channels};
      // The skip's first gradient: its encoder consumer adds to it below.
      if (skip >= 0) parts[count++] = {enc_b_[skip].grad.data(), enc_b_[skip].out_channels};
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
    profiler_.Time(upconv_[d].name, true, upconv_[d].macs(), [&] {
      upconv_[d].Backward(up_in_[d].data(), d_up_in_[d].data(), false, &params_, &workspace_);
    });
    Tensor<T>& below = d == 0 ? enc_b_[kEncoderBlocks - 1].grad : iconv_[d - 1].grad;
    const TensorShape& bs = below.shape;
    profiler_.Time("upsample", true, 0.0, [&] {
      Upsample2xBackward(d_up_in_[d].data(), below.data(), static_cast<std::size_t>(bs.n) * bs.c, bs.h, bs.w, false);
    });
  }
  for (int i = kEncoderBlocks - 1; i >= 0; --i) {
    profiler_.Time(enc_b_[i].name, true, enc_b_[i].macs(), [&] {
      enc_b_[i].Backward(enc_a_[i].out.data(), enc_a_[i].grad.data(), false, &params_, &workspace_);
    });
    profiler_.Time(enc_a_[i].name, true, enc_a_[i].macs(), [&] {
      if (i == 0)
        enc_a_[i].Backward(input_.data(), nullptr, false, &params_, &workspace_);
      else
        enc_a_[i].Backward(enc_b_[i - 1].out.data(), enc_b_[i - 1].grad.data(), true, &params_, &workspace_);
    });
  }
}

template <typename T>
double DepthNet<T>::MacsPerImage(int height, int width) const {
  double macs = 0.0;
  auto add = [&macs](const ConvLayer<T>& l, int h, int w) {
    Conv2dShape s;
    s.in_channels = l.in_channels;
    s.out_channels = l.out_channels;
    s.in_height = h;
    s.in_width = w;
    s.kernel = l.kernel;
    s.stride = l.stride;
    macs += s.macs();
    return std::make_pair(s.out_height(), s.out_width());
  };
  int h = height, w = width;
  for (int i = 0; i < kEncoderBlocks; ++i) {
    std::tie(h, w) = add(enc_a_[i], h, w);
    add(enc_b_[i], h, w);
  }
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d;
    h *= 2;
    w *= 2;
    add(upconv_[d], h, w);
    add(iconv_[d], h, w);
    if (HasHead(j)) add(heads_[j - 1], h, w);
  }
  return macs;
}

template <typename T>
std::size_t DepthNet<T>::workspace_allocations() const {
  std::size_t n = workspace_.allocations() + input_.buffer.allocations();
  auto layer = [&n](const ConvLayer<T>& l) { n += l.out.buffer.allocations() + l.grad.buffer.allocations(); };
  for (const auto& l : enc_a_) layer(l);
  for (const auto& l : enc_b_) layer(l);
  for (const auto& l : upconv_) layer(l);
  for (const auto& l : iconv_) layer(l);
  for (const auto& l : heads_) layer(l);
  for (int d = 0; d < kEncoderBlocks; ++d)
    n += up_in_[d].buffer.allocations() + d_up_in_[d].buffer.allocations() + concat_[d].buffer.allocations() +
         d_concat_[d].buffer.allocations();
  for (int u = 0; u < 3; ++u) n += up_disp_[u].buffer.allocations() + d_up_disp_[u].buffer.allocations();
  return n;
}

template class DepthNet<float>;
template class DepthNet<double>;

}  // namespace zdepth::nn
