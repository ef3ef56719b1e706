#ifndef ZDEPTH_SRC_IMAGE_IMAGE_H_
#define ZDEPTH_SRC_IMAGE_IMAGE_H_

// Float image, planar (C, H, W), intensities in [0, 1]. Planar so that a channel row is
// a contiguous array for the horizontal sampler, and so that images feed the trainer's
// NCHW tensors without reshuffling.

#include <cassert>
#include <cstddef>
#include <vector>

namespace zdepth {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> data;  // C * H * W

  Image() = default;
  Image(int w, int h, int c, float fill = 0.0f)
      : width(w), height(h), channels(c), data(static_cast<std::size_t>(w) * h * c, fill) {}

  bool empty() const { return data.empty(); }
  std::size_t plane_size() const { return static_cast<std::size_t>(width) * height; }

  float* row(int c, int y) { return data.data() + (static_cast<std::size_t>(c) * height + y) * width; }
  const float* row(int c, int y) const {
    return data.data() + (static_cast<std::size_t>(c) * height + y) * width;
  }
  float& at(int c, int y, int x) {
    assert(c >= 0 && c < channels && y >= 0 && y < height && x >= 0 && x < width);
    return row(c, y)[x];
  }
  float at(int c, int y, int x) const {
    assert(c >= 0 && c < channels && y >= 0 && y < height && x >= 0 && x < width);
    return row(c, y)[x];
  }
};

// Grey = mean of the colour channels, as the paper authors' released patch cost does.
Image ToGrey(const Image& image);
// The same into *grey, reusing its storage (grey must not be image).
void ToGrey(const Image& image, Image* grey);

// Mean over all samples of all channels.
double MeanIntensity(const Image& image);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_IMAGE_H_
