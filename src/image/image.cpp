#include "src/image/image.h"

namespace zdepth {

Image ToGrey(const Image& image) {
  Image grey(image.width, image.height, 1);
  const std::size_t plane = image.plane_size();
  const float inv = 1.0f / static_cast<float>(image.channels);
  for (int c = 0; c < image.channels; ++c) {
    const float* src = image.data.data() + c * plane;
    for (std::size_t i = 0; i < plane; ++i) grey.data[i] += src[i] * inv;
  }
  return grey;
}

double MeanIntensity(const Image& image) {
  double sum = 0.0;
  for (float v : image.data) sum += v;
  return image.data.empty() ? 0.0 : sum / static_cast<double>(image.data.size());
}

}  // namespace zdepth
