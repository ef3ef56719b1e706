#include "src/image/bilinear_resize.h"

#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace zdepth {

Image ResizeBilinear(const Image& map, int width, int height) {
  if (map.channels != 1 || map.empty()) throw std::invalid_argument("ResizeBilinear: need a non-empty 1-channel map");
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("ResizeBilinear: size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be positive");
  }
  if (width == map.width && height == map.height) return map;
  const cv::Mat src(map.height, map.width, CV_32F, const_cast<float*>(map.data.data()));
  Image out(width, height, 1);
  cv::Mat dst(height, width, CV_32F, out.data.data());
  cv::resize(src, dst, cv::Size(width, height), 0.0, 0.0, cv::INTER_LINEAR);
  return out;
}

}  // namespace zdepth
