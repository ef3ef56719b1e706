#include "src/io/disparity_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "src/io/disparity_png.h"
#include "src/io/pfm.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"

namespace zdepth {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Image ReadPng(const std::string& path, double scale, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(what + " '" + path + "': no such file");
  cv::Mat raw;
  try {
    raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(what + " '" + path + "': unreadable (" + e.what() + ")");
  }
  if (raw.empty()) throw InputError(what + " '" + path + "': unreadable or corrupt image");
  if (raw.channels() != 1 || (raw.depth() != CV_8U && raw.depth() != CV_16U)) {
    throw InputError(what + " '" + path + "': not a single-channel 8- or 16-bit image");
  }
  if (raw.depth() == CV_16U) return ReadScaledUint16Png(path, scale > 0.0 ? scale : kDisparityPngScale, what);
  const double s = scale > 0.0 ? scale : 1.0;
  Image map(raw.cols, raw.rows, 1);
  for (int y = 0; y < raw.rows; ++y) {
    const unsigned char* v = raw.ptr<unsigned char>(y);
    for (int x = 0; x < raw.cols; ++x) map.at(0, y, x) = static_cast<float>(v[x] / s);
  }
  return map;
}

}  // namespace

Image ReadDisparityFile(const std::string& path, double scale, const std::string& what) {
  if (scale < 0.0 || !std::isfinite(scale)) throw InputError(what + " '" + path + "': scale must be >= 0 (0 = automatic)");
  const std::string ext = Extension(path);
  if (ext == ".png") return ReadPng(path, scale, what);
  Image map;
  if (ext == ".pfm") {
    map = ReadPfm(path);
    for (float& v : map.data)
      if (!std::isfinite(v)) v = 0.0f;
  } else if (ext == ".npy") {
    kitti::NpyReadOptions options;
    options.accept_rank2 = true;
    const kitti::NpyFloatStack stack = kitti::ReadNpyFloatStack(path, options);
    if (stack.count != 1) {
      throw InputError(what + " '" + path + "': holds " + std::to_string(stack.count) + " maps; need (H, W) or (1, H, W)");
    }
    map = stack.Slice(0);
  } else {
    throw InputError(what + " '" + path + "': unknown extension '" + ext + "' (need .png, .pfm or .npy)");
  }
  const double s = scale > 0.0 ? scale : 1.0;
  if (s != 1.0)
    for (float& v : map.data) v = static_cast<float>(v / s);
  return map;
}

}  // namespace zdepth
