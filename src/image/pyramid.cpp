#include "src/image/pyramid.h"

#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace zdepth {

Image ResizeArea(const Image& image, int width, int height) {
  if (width < 1 || height < 1) throw std::invalid_argument("ResizeArea: empty target size");
  Image out(width, height, image.channels);
  const int interpolation =
      (width <= image.width && height <= image.height) ? cv::INTER_AREA : cv::INTER_LINEAR;
  for (int c = 0; c < image.channels; ++c) {
    const cv::Mat src(image.height, image.width, CV_32F,
                      const_cast<float*>(image.row(c, 0)));
    cv::Mat dst(height, width, CV_32F, out.row(c, 0));
    cv::resize(src, dst, dst.size(), 0, 0, interpolation);
  }
  return out;
}

std::vector<Image> BuildPyramid(const Image& image, int levels) {
  if (levels < 1) throw std::invalid_argument("BuildPyramid: levels must be >= 1");
  std::vector<Image> pyramid;
  pyramid.push_back(image);
  for (int k = 1; k < levels; ++k) {
    const Image& prev = pyramid.back();
    const int w = prev.width / 2, h = prev.height / 2;
    if (w < 2 || h < 2) {
      throw std::invalid_argument("BuildPyramid: image of " + std::to_string(image.width) + "x" +
                                  std::to_string(image.height) + " too small for " +
                                  std::to_string(levels) + " levels");
    }
    pyramid.push_back(ResizeArea(prev, w, h));
  }
  return pyramid;
}

}  // namespace zdepth
