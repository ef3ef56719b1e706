#include "src/io/disparity_png.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "src/eval/disparity_metrics.h"
#include "src/io/stereo_pair.h"

namespace zdepth {

void WriteDisparityPng(const std::string& path, const Image& disparity) {
  if (disparity.channels != 1 || disparity.empty()) {
    throw std::runtime_error("WriteDisparityPng '" + path + "': need a non-empty 1-channel disparity");
  }
  cv::Mat out(disparity.height, disparity.width, CV_16UC1);
  for (int y = 0; y < disparity.height; ++y) {
    const float* d = disparity.row(0, y);
    uint16_t* o = out.ptr<uint16_t>(y);
    for (int x = 0; x < disparity.width; ++x) {
      if (!HasDisparity(d[x])) {
        o[x] = 0;
        continue;
      }
      const double v = std::round(kDisparityPngScale * d[x]);
      o[x] = static_cast<uint16_t>(std::clamp(v, 1.0, 65535.0));
    }
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, out);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("WriteDisparityPng '" + path + "': " + e.what());
  }
  if (!ok) throw std::runtime_error("WriteDisparityPng '" + path + "': could not write the file");
}

Image ReadDisparityPng(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError("disparity PNG '" + path + "': no such file");
  }
  cv::Mat raw;
  try {
    raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError("disparity PNG '" + path + "': unreadable (" + e.what() + ")");
  }
  if (raw.empty()) throw InputError("disparity PNG '" + path + "': unreadable or corrupt image");
  if (raw.type() != CV_16UC1) {
    throw InputError("disparity PNG '" + path + "': not a single-channel 16-bit image");
  }
  Image disparity(raw.cols, raw.rows, 1);
  for (int y = 0; y < raw.rows; ++y) {
    const uint16_t* v = raw.ptr<uint16_t>(y);
    float* d = disparity.row(0, y);
    for (int x = 0; x < raw.cols; ++x) d[x] = static_cast<float>(v[x] / kDisparityPngScale);
  }
  return disparity;
}

}  // namespace zdepth
