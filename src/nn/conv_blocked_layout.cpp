// The channel-blocked layout shared by the blocked convolutions (conv_blocked_layout.h): the
// NCHW tensors copied into and out of blocks of kB channels.
#include "src/nn/conv_blocked_layout.h"

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace zdepth::nn {

#if ZDEPTH_BLOCKED_BUILT

namespace ZDEPTH_BLOCKED_NS {

Blocked MakeBlocked(int batch, int in_channels, int out_channels, int height, int width, int k, int stride) {
  Blocked b;
  b.images = batch;
  b.in_blocks = Blocks(in_channels);
  b.last_block_channels = in_channels - (b.in_blocks - 1) * kB;
  b.out_blocks = Blocks(out_channels);
  b.k = b.kh = b.kw = k;
  b.stride = stride;
  const int p = (k - 1) / 2;
  b.pad = p;
  b.out_height = (height + 2 * p - k) / stride + 1;
  b.out_width = (width + 2 * p - k) / stride + 1;
  b.padded_height = height + 2 * p;
  b.padded_width = width + 2 * p;
  return b;
}

void ToBlocked(const float* in, int channels, int height, int width, const Blocked& b, float* in_b) {
  const int p = b.pad;
  const std::int64_t rows = static_cast<std::int64_t>(b.images) * b.in_blocks * b.padded_height;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int yp = static_cast<int>(r % b.padded_height), cb = static_cast<int>((r / b.padded_height) % b.in_blocks);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(b.padded_height) * b.in_blocks));
    float* dst = in_b + static_cast<std::size_t>(r) * b.padded_width * kB;
    std::memset(dst, 0, sizeof(float) * b.padded_width * kB);
    const int y = yp - p;
    if (y < 0 || y >= height) continue;
    for (int c = 0; c < kB; ++c) {
      const int ch = cb * kB + c;
      if (ch >= channels) break;
      const float* src = in + ((static_cast<std::size_t>(n) * channels + ch) * height + y) * width;
      float* d = dst + static_cast<std::size_t>(p) * kB + c;
      for (int x = 0; x < width; ++x) d[static_cast<std::size_t>(x) * kB] = src[x];
    }
  }
}

// One item per blocked row (n, block, y), so the row's kB channels are read from L1 rather
// than the whole block plane being streamed once per channel.
void FromBlocked(const float* out_b, const Blocked& b, int channels, int height, int width, const float* bias,
                 bool accumulate, float* out, Activation act, float act_scale) {
  const int blocks = Blocks(channels);
  const std::int64_t rows = static_cast<std::int64_t>(b.images) * blocks * height;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int y = static_cast<int>(r % height), cb = static_cast<int>((r / height) % blocks);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(height) * blocks));
    const float* row =
        out_b + n * b.out_image() + ((static_cast<std::size_t>(cb) * b.out_height + y) * b.out_width) * kB;
    for (int c = 0; c < kB; ++c) {
      const int ch = cb * kB + c;
      if (ch >= channels) break;
      const float* src = row + c;
      float* dst = out + ((static_cast<std::size_t>(n) * channels + ch) * height + y) * width;
      if (accumulate) {
        for (int x = 0; x < width; ++x) dst[x] += src[static_cast<std::size_t>(x) * kB];
      } else {
        const float bv = bias != nullptr ? bias[ch] : 0.0f;
        for (int x = 0; x < width; ++x) dst[x] = src[static_cast<std::size_t>(x) * kB] + bv;
        if (act != Activation::kIdentity) ActivationForward<float>(act, dst, dst, width, act_scale);
      }
    }
  }
}

}  // namespace ZDEPTH_BLOCKED_NS

#endif  // ZDEPTH_BLOCKED_BUILT

}  // namespace zdepth::nn
