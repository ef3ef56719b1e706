#include "src/image/image.h"

#include <stdexcept>

namespace zdepth {

void ToGrey(const Image& image, Image* grey) {
  if (grey == &image) throw std::invalid_argument("ToGrey: output aliases the input");
  grey->width = image.width;
  grey->height = image.height;
  grey->channels = 1;
  grey->data.assign(image.plane_size(), 0.0f);
  const std::size_t plane = image.plane_size();
  const float inv = 1.0f / static_cast<float>(image.channels);
  for (int c = 0; c < image.channels; ++c) {
    const float* src = image.data.data() + c * plane;
    for (std::size_t i = 0; i < plane; ++i) grey->data[i] += src[i] * inv;
  }
}

Image ToGrey(const Image& image) {
  Image grey;
  ToGrey(image, &grey);
  return grey;
}

double MeanIntensity(const Image& image) {
  double sum = 0.0;
  for (float v : image.data) sum += v;
  return image.data.empty() ? 0.0 : sum / static_cast<double>(image.data.size());
}

}  // namespace zdepth
