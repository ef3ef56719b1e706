#include "src/image/cv_convert.h"

#include <stdexcept>
#include <vector>

namespace zdepth {

Image FromMat(const cv::Mat& mat) {
  if (mat.empty()) throw std::invalid_argument("FromMat: empty matrix");
  double scale = 1.0;
  switch (mat.depth()) {
    case CV_8U: scale = 1.0 / 255.0; break;
    case CV_16U: scale = 1.0 / 65535.0; break;
    case CV_32F: scale = 1.0; break;
    default: throw std::invalid_argument("FromMat: unsupported pixel depth");
  }
  const int in_channels = mat.channels();
  if (in_channels != 1 && in_channels != 3 && in_channels != 4) {
    throw std::invalid_argument("FromMat: unsupported channel count");
  }
  const int channels = in_channels == 1 ? 1 : 3;
  cv::Mat f;
  mat.convertTo(f, CV_MAKETYPE(CV_32F, in_channels), scale);
  std::vector<cv::Mat> planes;
  cv::split(f, planes);
  Image image(mat.cols, mat.rows, channels);
  for (int c = 0; c < channels; ++c) {
    // OpenCV stores B, G, R; Image stores R, G, B.
    const cv::Mat& plane = planes[channels == 1 ? 0 : 2 - c];
    for (int y = 0; y < image.height; ++y) {
      const float* src = plane.ptr<float>(y);
      std::copy(src, src + image.width, image.row(c, y));
    }
  }
  return image;
}

cv::Mat ChannelToMat(const Image& image, int c) {
  return cv::Mat(image.height, image.width, CV_32F, const_cast<float*>(image.row(c, 0))).clone();
}

cv::Mat ToMat8U(const Image& image) {
  std::vector<cv::Mat> planes;
  for (int c = image.channels - 1; c >= 0; --c) {
    cv::Mat p;
    ChannelToMat(image, c).convertTo(p, CV_8U, 255.0);
    planes.push_back(p);
  }
  if (image.channels == 1) return planes[0];
  cv::Mat out;
  cv::merge(planes, out);
  return out;
}

}  // namespace zdepth
