#include "src/optimize/disparity_range.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "src/image/horizontal_sampler.h"
#include "src/image/pyramid.h"
#include "src/optimize/stereo_levels.h"

namespace zdepth {
namespace {

double NeighbourhoodMedian(const std::vector<double>& field, int w, int h, int x, int y) {
  double values[9];
  int n = 0;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) values[n++] = field[std::clamp(y + j, 0, h - 1) * w + std::clamp(x + i, 0, w - 1)];
  std::nth_element(values, values + 4, values + 9);
  return values[4];
}

}  // namespace

DisparityRangeEstimate EstimateMaxDisparity(const Image& left, const Image& right,
                                            const DisparityOptimizerOptions& options,
                                            double search_fraction) {
  const int num_levels = static_cast<int>(options.patch_sizes.size());
  const StereoLevel coarse = BuildStereoLevels(left, right, num_levels).back();
  const int w = coarse.width(), h = coarse.height();
  DisparityFields fields;
  WinnerTakeAll(coarse, options.patch_sizes.back(), options.weights, search_fraction * w, &fields);
  std::vector<double> reliable;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double d = fields.left[fields.index(x, y)];
      const double d_right = SampleRow(fields.right.data() + fields.index(0, y), w, x - d);
      if (x - d >= 0.0 && std::abs(d - d_right) <= 1.0 && d == NeighbourhoodMedian(fields.left, w, h, x, y)) {
        reliable.push_back(d);
      }
    }
  DisparityRangeEstimate estimate;
  estimate.reliable_fraction = static_cast<double>(reliable.size()) / (static_cast<double>(w) * h);
  double coarse_max = search_fraction * w;
  if (!reliable.empty()) {
    const std::size_t rank = std::min(reliable.size() - 1, static_cast<std::size_t>(0.99 * reliable.size()));
    std::nth_element(reliable.begin(), reliable.begin() + rank, reliable.end());
    coarse_max = std::min(coarse_max, 1.5 * reliable[rank] + 1.0);
  }
  estimate.max_disparity = coarse_max * DisparityScale(w, left.width);
  return estimate;
}

}  // namespace zdepth
