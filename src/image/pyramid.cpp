#include "src/image/pyramid.h"

#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace zdepth {

void ResizeArea(const Image& image, int width, int height, Image* out) {
  if (width < 1 || height < 1) throw std::invalid_argument("ResizeArea: empty target size");
  if (out == &image) throw std::invalid_argument("ResizeArea: output aliases the input");
  out->width = width;
  out->height = height;
  out->channels = image.channels;
  out->data.resize(static_cast<std::size_t>(width) * height * image.channels);
  const int interpolation =
      (width <= image.width && height <= image.height) ? cv::INTER_AREA : cv::INTER_LINEAR;
  for (int c = 0; c < image.channels; ++c) {
    const cv::Mat src(image.height, image.width, CV_32F,
                      const_cast<float*>(image.row(c, 0)));
    cv::Mat dst(height, width, CV_32F, out->row(c, 0));
    cv::resize(src, dst, dst.size(), 0, 0, interpolation);
  }
}

Image ResizeArea(const Image& image, int width, int height) {
  Image out;
  ResizeArea(image, width, height, &out);
  return out;
}

void BuildPyramid(const Image& image, int levels, std::vector<Image>* pyramid) {
  if (levels < 1) throw std::invalid_argument("BuildPyramid: levels must be >= 1");
  for (const Image& level : *pyramid) {
    if (&level == &image) throw std::invalid_argument("BuildPyramid: output aliases the input");
  }
  pyramid->resize(levels);
  (*pyramid)[0].width = image.width;
  (*pyramid)[0].height = image.height;
  (*pyramid)[0].channels = image.channels;
  (*pyramid)[0].data.assign(image.data.begin(), image.data.end());
  for (int k = 1; k < levels; ++k) {
    const Image& prev = (*pyramid)[k - 1];
    const int w = prev.width / 2, h = prev.height / 2;
    if (w < 2 || h < 2) {
      throw std::invalid_argument("BuildPyramid: image of " + std::to_string(image.width) + "x" +
                                  std::to_string(image.height) + " too small for " +
                                  std::to_string(levels) + " levels");
    }
    ResizeArea(prev, w, h, &(*pyramid)[k]);
  }
}

std::vector<Image> BuildPyramid(const Image& image, int levels) {
  std::vector<Image> pyramid;
  BuildPyramid(image, levels, &pyramid);
  return pyramid;
}

}  // namespace zdepth
