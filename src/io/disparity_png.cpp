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

void WriteScaledUint16Png(const std::string& path, const Image& map, double scale, const std::string& what) {
  if (map.channels != 1 || map.empty()) {
    throw std::runtime_error("write " + what + " '" + path + "': need a non-empty 1-channel map");
  }
  cv::Mat out(map.height, map.width, CV_16UC1);
  for (int y = 0; y < map.height; ++y) {
    const float* d = map.row(0, y);
    uint16_t* o = out.ptr<uint16_t>(y);
    for (int x = 0; x < map.width; ++x) {
      if (!HasDisparity(d[x])) {
        o[x] = 0;
        continue;
      }
      const double v = std::round(scale * d[x]);
      o[x] = static_cast<uint16_t>(std::clamp(v, 1.0, 65535.0));
    }
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, out);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("write " + what + " '" + path + "': " + e.what());
  }
  if (!ok) throw std::runtime_error("write " + what + " '" + path + "': could not write the file");
}

Image ReadScaledUint16Png(const std::string& path, double scale, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(what + " '" + path + "': no such file");
  }
  cv::Mat raw;
  try {
    raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(what + " '" + path + "': unreadable (" + e.what() + ")");
  }
  if (raw.empty()) throw InputError(what + " '" + path + "': unreadable or corrupt image");
  if (raw.type() != CV_16UC1) {
    throw InputError(what + " '" + path + "': not a single-channel 16-bit image");
  }
  Image map(raw.cols, raw.rows, 1);
  for (int y = 0; y < raw.rows; ++y) {
    const uint16_t* v = raw.ptr<uint16_t>(y);
    float* d = map.row(0, y);
    for (int x = 0; x < raw.cols; ++x) d[x] = static_cast<float>(v[x] / scale);
  }
  return map;
}

void WriteDisparityPng(const std::string& path, const Image& disparity) {
  WriteScaledUint16Png(path, disparity, kDisparityPngScale, "disparity PNG");
}

Image ReadDisparityPng(const std::string& path) { return ReadScaledUint16Png(path, kDisparityPngScale, "disparity PNG"); }

}  // namespace zdepth
