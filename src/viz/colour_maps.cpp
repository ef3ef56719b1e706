#include "src/viz/colour_maps.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "src/eval/disparity_metrics.h"

namespace zdepth {

cv::Mat ColourDisparity(const Image& disparity, double max_disparity) {
  if (disparity.channels != 1) throw std::invalid_argument("ColourDisparity: need a 1-channel disparity");
  if (!(max_disparity > 0.0)) throw std::invalid_argument("ColourDisparity: max_disparity must be > 0");
  cv::Mat grey(disparity.height, disparity.width, CV_8UC1);
  cv::Mat known(disparity.height, disparity.width, CV_8UC1);
  for (int y = 0; y < disparity.height; ++y) {
    const float* d = disparity.row(0, y);
    for (int x = 0; x < disparity.width; ++x) {
      const bool has = HasDisparity(d[x]);
      known.at<uint8_t>(y, x) = has ? 255 : 0;
      const double t = has ? std::clamp(d[x] / max_disparity, 0.0, 1.0) : 0.0;
      grey.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(255.0 * t));
    }
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), known == 0);
  return colour;
}

cv::Mat ColourDisparityError(const Image& disparity, const Image& gt, const Image& visible) {
  if (disparity.width != gt.width || disparity.height != gt.height || visible.width != gt.width ||
      visible.height != gt.height) {
    throw std::invalid_argument("ColourDisparityError: disparity, GT and mask sizes differ");
  }
  // BGR of the bins: <= 1, (1, 2], (2, 4], > 4 px, no value.
  const cv::Vec3b bins[5] = {{149, 54, 49}, {209, 173, 116}, {97, 174, 253}, {39, 48, 215}, {255, 255, 255}};
  cv::Mat out(gt.height, gt.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < gt.height; ++y) {
    for (int x = 0; x < gt.width; ++x) {
      const float g = gt.at(0, y, x);
      if (!(std::isfinite(g) && g > 0.0f)) continue;
      const float d = disparity.at(0, y, x);
      int bin = 4;
      if (HasDisparity(d)) {
        const double e = std::abs(static_cast<double>(d) - g);
        bin = e <= 1.0 ? 0 : e <= 2.0 ? 1 : e <= 4.0 ? 2 : 3;
      }
      cv::Vec3b c = bins[bin];
      if (!(visible.at(0, y, x) > 0.5f)) c = c / 2;
      out.at<cv::Vec3b>(y, x) = c;
    }
  }
  return out;
}

cv::Vec3b RedYellow(float v) {
  if (!std::isfinite(v)) return {0, 0, 0};
  const double t = std::clamp(static_cast<double>(v), 0.0, 1.0);
  return {0, static_cast<uint8_t>(std::lround(255.0 * t)), 255};
}

cv::Mat ColourRedYellow(const Image& values) {
  if (values.channels != 1) throw std::invalid_argument("ColourRedYellow: need a 1-channel map");
  cv::Mat out(values.height, values.width, CV_8UC3);
  for (int y = 0; y < values.height; ++y) {
    const float* v = values.row(0, y);
    for (int x = 0; x < values.width; ++x) out.at<cv::Vec3b>(y, x) = RedYellow(v[x]);
  }
  return out;
}

}  // namespace zdepth
