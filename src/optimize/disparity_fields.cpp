#include "src/optimize/disparity_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/image/pyramid.h"

namespace zdepth {

Image FieldToImage(const std::vector<double>& field, int width, int height) {
  Image image(width, height, 1);
  for (std::size_t i = 0; i < field.size(); ++i) image.data[i] = static_cast<float>(field[i]);
  return image;
}

DisparityFields UpsampleFields(const DisparityFields& coarse, int width, int height) {
  DisparityFields fine(width, height);
  const double scale = DisparityScale(coarse.width, width);
  for (View v : {View::kLeft, View::kRight}) {
    const Image up = ResizeArea(FieldToImage(coarse.of(v), coarse.width, coarse.height), width, height);
    std::vector<double>& out = fine.of(v);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = scale * up.data[i];
  }
  return fine;
}

std::vector<double> RightFromLeft(const std::vector<double>& left, int width, int height) {
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  std::vector<double> right(left.size(), kNone);
  std::vector<double> from_left(width), from_right(width);
  for (int y = 0; y < height; ++y) {
    double* row = right.data() + static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      const double d = left[static_cast<std::size_t>(y) * width + x];
      const long xr = std::lround(x - d);
      if (xr >= 0 && xr < width) row[xr] = std::max(row[xr], d);
    }
    double last = kNone;
    for (int x = 0; x < width; ++x) from_left[x] = last = row[x] != kNone ? row[x] : last;
    last = kNone;
    for (int x = width - 1; x >= 0; --x) from_right[x] = last = row[x] != kNone ? row[x] : last;
    for (int x = 0; x < width; ++x) {
      if (row[x] != kNone) continue;
      const double a = from_left[x], b = from_right[x];
      row[x] = a == kNone ? (b == kNone ? 0.0 : b) : (b == kNone ? a : std::min(a, b));
    }
  }
  return right;
}

}  // namespace zdepth
