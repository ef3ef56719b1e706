#include "src/eval/narrow_foreground.h"

#include <algorithm>
#include <stdexcept>

namespace zdepth {

NarrowForeground FindNarrowForeground(const Image& gt_disparity, const NarrowForegroundOptions& options) {
  if (gt_disparity.channels != 1) throw std::invalid_argument("narrow foreground: the GT must be 1-channel");
  if (options.offset < 1 || !(options.ratio > 1.0)) {
    throw std::invalid_argument("narrow foreground: need offset >= 1 and ratio > 1");
  }
  const int w = gt_disparity.width, h = gt_disparity.height, o = options.offset;
  NarrowForeground out;
  out.offset = o;
  out.mask.assign(gt_disparity.plane_size(), 0);
  out.background.assign(gt_disparity.plane_size(), 0.0f);
  for (int y = 0; y < h; ++y) {
    const float* g = gt_disparity.row(0, y);
    for (int x = o; x + o < w; ++x) {
      const float left = g[x - o], right = g[x + o];
      if (!(g[x] > 0.0f && left > 0.0f && right > 0.0f)) continue;
      const float b = std::max(left, right);
      if (!(g[x] > options.ratio * b)) continue;
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      out.mask[i] = 1;
      out.background[i] = b;
      ++out.pixels;
    }
  }
  return out;
}

NarrowForegroundScore ScoreNarrowForeground(const NarrowForeground& narrow, const Image& gt_disparity,
                                            const Image& predicted_px) {
  if (predicted_px.channels != 1 || predicted_px.width != gt_disparity.width ||
      predicted_px.height != gt_disparity.height || narrow.mask.size() != gt_disparity.plane_size()) {
    throw std::invalid_argument("narrow foreground: the prediction, the GT and the mask must have one size");
  }
  NarrowForegroundScore score;
  const int o = narrow.offset;
  for (std::size_t i = 0; i < narrow.mask.size(); ++i) {
    if (!narrow.mask[i]) continue;  // a masked pixel has x - o >= 0 and x + o < W
    const double g = gt_disparity.data[i], p = predicted_px.data[i];
    const double p_background = std::max(predicted_px.data[i - o], predicted_px.data[i + o]);
    ++score.pixels;
    if (p - p_background > 0.5 * (g - narrow.background[i])) ++score.resolved;
    if (!IsD1Outlier(p, g, D1Rule::kMonodepth)) ++score.d1_inliers;
  }
  return score;
}

NarrowForegroundScore& operator+=(NarrowForegroundScore& total, const NarrowForegroundScore& image) {
  total.pixels += image.pixels;
  total.resolved += image.resolved;
  total.d1_inliers += image.d1_inliers;
  return total;
}

}  // namespace zdepth
