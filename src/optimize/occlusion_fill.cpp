#include "src/optimize/occlusion_fill.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "src/image/horizontal_sampler.h"

namespace zdepth {
namespace {

// direction -1: the left view (match at x - d); +1: the right view (x + d).
std::vector<bool> Consistent(const std::vector<double>& self, const std::vector<double>& other, int w, int h,
                             double direction, double tolerance) {
  std::vector<bool> ok(self.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double d = self[y * w + x], u = x + direction * d;
      ok[y * w + x] = u >= 0.0 && u <= w - 1 && std::abs(d - SampleRow(other.data() + y * w, w, u)) <= tolerance;
    }
  return ok;
}

std::size_t FillRows(const std::vector<bool>& ok, int w, int h, std::vector<double>* field) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::size_t filled = 0;
  std::vector<double> from_left(w), from_right(w);
  for (int y = 0; y < h; ++y) {
    double* d = field->data() + y * w;
    const auto good = [&](int x) { return static_cast<bool>(ok[y * w + x]); };
    double last = kNone;
    for (int x = 0; x < w; ++x) from_left[x] = last = good(x) ? d[x] : last;
    last = kNone;
    for (int x = w - 1; x >= 0; --x) from_right[x] = last = good(x) ? d[x] : last;
    for (int x = 0; x < w; ++x) {
      if (good(x)) continue;
      const double fill = std::min(from_left[x], from_right[x]);
      if (fill == kNone) continue;
      d[x] = fill;
      ++filled;
    }
  }
  return filled;
}

}  // namespace

ConsistencyMasks CheckConsistency(const DisparityFields& fields, double tolerance) {
  const int w = fields.width, h = fields.height;
  return {Consistent(fields.left, fields.right, w, h, -1.0, tolerance),
          Consistent(fields.right, fields.left, w, h, 1.0, tolerance)};
}

ConsistencyMasks Intersect(const ConsistencyMasks& a, const ConsistencyMasks& b) {
  ConsistencyMasks out = a;
  for (std::size_t i = 0; i < out.left.size(); ++i) out.left[i] = a.left[i] && b.left[i];
  for (std::size_t i = 0; i < out.right.size(); ++i) out.right[i] = a.right[i] && b.right[i];
  return out;
}

OcclusionFillReport FillInconsistentPixels(const ConsistencyMasks& masks, DisparityFields* fields) {
  OcclusionFillReport report;
  report.filled_left = FillRows(masks.left, fields->width, fields->height, &fields->left);
  report.filled_right = FillRows(masks.right, fields->width, fields->height, &fields->right);
  return report;
}

}  // namespace zdepth
