#include "src/io/stereo_pair.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "src/image/cv_convert.h"
#include "src/image/pyramid.h"

namespace zdepth {
namespace {

std::string SizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

cv::Mat ReadMat(const std::string& path, const std::string& what, int flags) {
  if (path.empty()) throw InputError(what + ": no path given");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(what + " '" + path + "': no such file");
  }
  cv::Mat mat;
  try {
    mat = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw InputError(what + " '" + path + "': unreadable image (" + e.what() + ")");
  }
  if (mat.empty()) throw InputError(what + " '" + path + "': unreadable or corrupt image");
  return mat;
}

std::string PairName(const std::string& left_path) {
  const std::filesystem::path p(left_path);
  const std::string folder = p.parent_path().filename().string();
  return folder.empty() ? p.stem().string() : folder;
}

Image LoadGt(const StereoPairOptions& o, int full_w, int full_h, int w, int h) {
  const cv::Mat raw = ReadMat(o.gt_path, "ground truth", cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (raw.cols != full_w || raw.rows != full_h) {
    throw InputError("ground truth '" + o.gt_path + "': size " + SizeText(raw.cols, raw.rows) +
                     " differs from the left image's " + SizeText(full_w, full_h));
  }
  if (!(o.gt_scale > 0.0) || !std::isfinite(o.gt_scale)) {
    throw InputError("ground truth '" + o.gt_path + "': gt_scale must be positive");
  }
  cv::Mat disparity;
  raw.convertTo(disparity, CV_32F, 1.0 / o.gt_scale);
  if (w != full_w || h != full_h) {
    cv::Mat resized;
    cv::resize(disparity, resized, cv::Size(w, h), 0, 0, cv::INTER_NEAREST);
    disparity = resized * DisparityScale(full_w, w);
  }
  Image gt = FromMat(disparity);
  if (CountValidGt(gt) == 0) {
    throw InputError("ground truth '" + o.gt_path + "': no pixel has a known disparity (all zero)");
  }
  return gt;
}

}  // namespace

Image LoadImageFile(const std::string& path, const std::string& what) {
  return FromMat(ReadMat(path, what, cv::IMREAD_COLOR));
}

size_t CountValidGt(const Image& gt) {
  size_t n = 0;
  for (float v : gt.data) n += (v > 0.0f && std::isfinite(v)) ? 1 : 0;
  return n;
}

StereoPair LoadStereoPair(const StereoPairOptions& o) {
  if (!(o.scale > 0.0 && o.scale <= 1.0)) {
    std::ostringstream msg;
    msg << "scale " << o.scale << " must be in (0, 1]";
    throw InputError(msg.str());
  }
  StereoPair pair;
  Image left = LoadImageFile(o.left_path, "left image");
  Image right = LoadImageFile(o.right_path, "right image");
  if (left.width != right.width || left.height != right.height) {
    throw InputError("right image '" + o.right_path + "': size " + SizeText(right.width, right.height) +
                     " differs from left image '" + o.left_path + "' (" +
                     SizeText(left.width, left.height) + ")");
  }
  pair.full_width = left.width;
  pair.full_height = left.height;
  pair.scale = o.scale;
  pair.name = PairName(o.left_path);
  const int w = static_cast<int>(std::lround(o.scale * left.width));
  const int h = static_cast<int>(std::lround(o.scale * left.height));
  if (w < 16 || h < 16) {
    throw InputError("left image '" + o.left_path + "': " + SizeText(w, h) +
                     " after scaling is smaller than 16x16");
  }
  if (w != left.width || h != left.height) {
    left = ResizeArea(left, w, h);
    right = ResizeArea(right, w, h);
  }
  pair.left = std::move(left);
  pair.right = std::move(right);
  if (!o.gt_path.empty()) pair.gt = LoadGt(o, pair.full_width, pair.full_height, w, h);
  return pair;
}

}  // namespace zdepth
