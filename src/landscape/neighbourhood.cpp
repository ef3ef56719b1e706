#include "src/landscape/neighbourhood.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

namespace zdepth {
namespace {

// The window's rows and columns clipped to the image.
struct Window {
  int x0, x1, y0, y1;  // inclusive
};

Window ClippedWindow(const Image& image, int x, int y, int window) {
  assert(window >= 1 && window % 2 == 1);
  const int r = window / 2;
  return {std::max(x - r, 0), std::min(x + r, image.width - 1), std::max(y - r, 0),
          std::min(y + r, image.height - 1)};
}

}  // namespace

Image GradientMagnitude(const Image& grey) {
  Image g(grey.width, grey.height, 1);
  for (int y = 0; y < grey.height; ++y) {
    const int ym = std::max(y - 1, 0), yp = std::min(y + 1, grey.height - 1);
    for (int x = 0; x < grey.width; ++x) {
      const int xm = std::max(x - 1, 0), xp = std::min(x + 1, grey.width - 1);
      const double gx = (grey.at(0, y, xp) - grey.at(0, y, xm)) / 2.0;
      const double gy = (grey.at(0, yp, x) - grey.at(0, ym, x)) / 2.0;
      g.at(0, y, x) = static_cast<float>(std::sqrt(gx * gx + gy * gy));
    }
  }
  return g;
}

double WindowMean(const Image& map, int x, int y, int window) {
  const Window w = ClippedWindow(map, x, y, window);
  double sum = 0.0;
  for (int j = w.y0; j <= w.y1; ++j)
    for (int i = w.x0; i <= w.x1; ++i) sum += map.at(0, j, i);
  return sum / ((w.x1 - w.x0 + 1) * (w.y1 - w.y0 + 1));
}

double GtRangeInWindow(const Image& gt, int x, int y, int window) {
  const Window w = ClippedWindow(gt, x, y, window);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int known = 0;
  for (int j = w.y0; j <= w.y1; ++j)
    for (int i = w.x0; i <= w.x1; ++i) {
      const double d = gt.at(0, j, i);
      if (!(d > 0.0)) continue;
      lo = std::min(lo, d);
      hi = std::max(hi, d);
      ++known;
    }
  return known >= 2 ? hi - lo : 0.0;
}

std::vector<TextureClass> TertileClasses(const std::vector<double>& values) {
  const size_t n = values.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<TextureClass> classes(n);
  for (size_t rank = 0; rank < n; ++rank) classes[order[rank]] = static_cast<TextureClass>(3 * rank / n);
  return classes;
}

}  // namespace zdepth
