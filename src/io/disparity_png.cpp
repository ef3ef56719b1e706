#include "src/io/disparity_png.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "src/eval/disparity_metrics.h"
#include "src/io/file_bytes.h"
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
    // zlib level 4 with the default strategy: about 3.5x smaller than OpenCV's default for
    // dense maps (its RLE strategy) at the same encoding time.
    ok = cv::imwrite(path, out, {cv::IMWRITE_PNG_COMPRESSION, 4});
  } catch (const cv::Exception& e) {
    throw std::runtime_error("write " + what + " '" + path + "': " + e.what());
  }
  if (!ok) throw std::runtime_error("write " + what + " '" + path + "': could not write the file");
}

Image DecodeScaledUint16Png(const std::string& bytes, double scale, const std::string& what,
                            const std::string& name) {
  cv::Mat raw;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                         const_cast<char*>(bytes.data()));  // imdecode only reads it
    if (!bytes.empty()) raw = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(what + " '" + name + "': unreadable (" + e.what() + ")");
  }
  if (raw.empty()) throw InputError(what + " '" + name + "': unreadable or corrupt image");
  if (raw.type() != CV_16UC1) {
    throw InputError(what + " '" + name + "': not a single-channel 16-bit image");
  }
  Image map(raw.cols, raw.rows, 1);
  for (int y = 0; y < raw.rows; ++y) {
    const uint16_t* v = raw.ptr<uint16_t>(y);
    float* d = map.row(0, y);
    for (int x = 0; x < raw.cols; ++x) d[x] = static_cast<float>(v[x] / scale);
  }
  return map;
}

Image ReadScaledUint16Png(const std::string& path, double scale, const std::string& what) {
  // 1 GiB: far above any KITTI map, and a guard against reading a wrong huge file.
  return DecodeScaledUint16Png(ReadFileBytes(path, what, std::size_t{1} << 30), scale, what, path);
}

void WriteDisparityPng(const std::string& path, const Image& disparity) {
  WriteScaledUint16Png(path, disparity, kDisparityPngScale, "disparity PNG");
}

Image ReadDisparityPng(const std::string& path) { return ReadScaledUint16Png(path, kDisparityPngScale, "disparity PNG"); }

}  // namespace zdepth
