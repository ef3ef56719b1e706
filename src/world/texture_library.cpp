#include "src/world/texture_library.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "src/image/cv_convert.h"
#include "src/image/pyramid.h"

namespace zdepth {
namespace world {

TextureLibrary TextureLibrary::Load(const std::string& dir, int max_side, double metres_per_image) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error("textures: " + dir + " is not a directory");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (entry.is_regular_file() && (ext == ".jpg" || ext == ".jpeg" || ext == ".png")) {
      files.push_back(entry.path().string());
    }
  }
  if (ec) throw std::runtime_error("textures: cannot list " + dir + ": " + ec.message());
  std::sort(files.begin(), files.end());
  TextureLibrary library;
  library.metres_per_image_ = metres_per_image;
  for (const std::string& file : files) {
    cv::Mat mat = cv::imread(file, cv::IMREAD_COLOR);
    if (mat.empty() || mat.cols < 16 || mat.rows < 16) continue;
    const double scale = std::min(1.0, static_cast<double>(max_side) / std::max(mat.cols, mat.rows));
    if (scale < 1.0) cv::resize(mat, mat, cv::Size(), scale, scale, cv::INTER_AREA);
    const Image image = FromMat(mat);
    int levels = 1;
    while ((image.width >> levels) >= 4 && (image.height >> levels) >= 4) ++levels;
    library.photos_.push_back(BuildPyramid(image, levels));
    library.names_.push_back(fs::path(file).filename().string());
  }
  if (library.photos_.empty()) throw std::runtime_error("textures: no readable .jpg/.png image in " + dir);
  return library;
}

Vec3 TextureLibrary::Sample(int photo, double u, double v, double footprint) const {
  const std::vector<Image>& pyramid = photos_[photo];
  const double texel0 = metres_per_image_ / pyramid[0].width;
  int level = 0;
  while (level + 1 < static_cast<int>(pyramid.size()) && texel0 * (1 << (level + 1)) <= footprint) ++level;
  const Image& im = pyramid[level];
  const double scale = im.width / metres_per_image_;
  // Image rows run downwards, façade v upwards.
  const double x = u * scale - 0.5, y = -v * scale - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double ax = x - fx, ay = y - fy;
  auto wrap = [](long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const int x0 = wrap(static_cast<long>(fx), im.width), x1 = wrap(static_cast<long>(fx) + 1, im.width);
  const int y0 = wrap(static_cast<long>(fy), im.height), y1 = wrap(static_cast<long>(fy) + 1, im.height);
  double out[3];
  for (int c = 0; c < 3; ++c) {
    const double top = im.at(c, y0, x0) + ax * (im.at(c, y0, x1) - im.at(c, y0, x0));
    const double bottom = im.at(c, y1, x0) + ax * (im.at(c, y1, x1) - im.at(c, y1, x0));
    out[c] = top + ay * (bottom - top);
  }
  return {out[0], out[1], out[2]};
}

}  // namespace world
}  // namespace zdepth
