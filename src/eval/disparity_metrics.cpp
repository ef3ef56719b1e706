#include "src/eval/disparity_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace zdepth {
namespace {

bool GtKnown(float g) { return std::isfinite(g) && g > 0.0f; }

void CheckSameSize(const Image& a, const Image& b, const std::string& what) {
  if (a.width != b.width || a.height != b.height || a.channels != 1 || b.channels != 1) {
    throw std::invalid_argument("EvaluateDisparity: " + what + " must be 1-channel and of the GT's size (" +
                                std::to_string(b.width) + "x" + std::to_string(b.height) + ")");
  }
}

}  // namespace

Image NonOccludedMask(const Image& gt) {
  Image mask(gt.width, gt.height, 1, 0.0f);
  for (int y = 0; y < gt.height; ++y) {
    const float* g = gt.row(0, y);
    float* m = mask.row(0, y);
    // Leftmost landing position x' - d(x') among the known pixels right of x.
    double min_landing = std::numeric_limits<double>::infinity();
    for (int x = gt.width - 1; x >= 0; --x) {
      if (!GtKnown(g[x])) continue;
      const double landing = x - static_cast<double>(g[x]);
      m[x] = (landing >= 0.0 && !(min_landing < landing)) ? 1.0f : 0.0f;
      min_landing = std::min(min_landing, landing);
    }
  }
  return mask;
}

DisparityMetrics EvaluateDisparity(const Image& disparity, const Image& gt, const Image* mask) {
  CheckSameSize(disparity, gt, "the disparity");
  if (mask != nullptr) CheckSameSize(*mask, gt, "the mask");
  DisparityMetrics m;
  std::size_t over[4] = {0, 0, 0, 0};
  const double thresholds[4] = {0.5, 1.0, 2.0, 4.0};
  double sum_abs = 0.0, sum_sq = 0.0;
  std::vector<double> errors;
  for (std::size_t i = 0; i < gt.data.size(); ++i) {
    if (!GtKnown(gt.data[i]) || (mask != nullptr && !(mask->data[i] > 0.5f))) continue;
    ++m.evaluated;
    if (!HasDisparity(disparity.data[i])) {
      for (std::size_t& o : over) ++o;
      continue;
    }
    const double e = std::abs(static_cast<double>(disparity.data[i]) - gt.data[i]);
    for (int t = 0; t < 4; ++t) over[t] += e > thresholds[t];
    sum_abs += e;
    sum_sq += e * e;
    errors.push_back(e);
  }
  if (m.evaluated == 0) throw std::invalid_argument("EvaluateDisparity: no pixel to evaluate");
  m.with_value = errors.size();
  const double n = static_cast<double>(m.evaluated);
  m.bad05 = 100.0 * over[0] / n;
  m.bad1 = 100.0 * over[1] / n;
  m.bad2 = 100.0 * over[2] / n;
  m.bad4 = 100.0 * over[3] / n;
  m.density = static_cast<double>(m.with_value) / n;
  if (errors.empty()) {
    m.avgerr = m.rms = m.a90 = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  const double count = static_cast<double>(errors.size());
  m.avgerr = sum_abs / count;
  m.rms = std::sqrt(sum_sq / count);
  const std::size_t rank = (9 * errors.size() + 9) / 10;  // ceil(0.9 m), 1-based, exact
  std::nth_element(errors.begin(), errors.begin() + (rank - 1), errors.end());
  m.a90 = errors[rank - 1];
  return m;
}

DisparityEvaluation EvaluateAgainstGt(const Image& disparity, const Image& gt) {
  const Image visible = NonOccludedMask(gt);
  return {EvaluateDisparity(disparity, gt), EvaluateDisparity(disparity, gt, &visible)};
}

}  // namespace zdepth
