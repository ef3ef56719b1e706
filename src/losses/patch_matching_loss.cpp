#include "src/losses/patch_matching_loss.h"

#include <cstddef>
#include <stdexcept>
#include <string>

#include "src/image/patch_statistics.h"
#include "src/losses/row_reduction.h"

namespace zdepth {

template <typename T>
double PatchMatchingForward(const Image& target_grey, const Image& source_grey, View view,
                            int patch_size, double epsilon, const T* disparity,
                            double pixels_per_unit, T* loss_map, PatchMatchingCache* cache) {
  const int width = target_grey.width, height = target_grey.height;
  const int n = patch_size;
  if (source_grey.width != width || source_grey.height != height || target_grey.channels != 1 ||
      source_grey.channels != 1) {
    throw std::invalid_argument("PatchMatchingForward: needs two grey images of one size");
  }
  if (n < 1 || n % 2 == 0 || n > kMaxPatchSize) {
    throw std::invalid_argument("PatchMatchingForward: patch size must be odd, 1.." +
                                std::to_string(kMaxPatchSize));
  }
  const double direction = SampleDirection(view);
  std::vector<double> local_sums;
  std::vector<double>* row_sums = &local_sums;
  double* dloss_dd = nullptr;
  if (cache != nullptr) {
    dloss_dd = cache->Prepare(target_grey.plane_size(), pixels_per_unit);
    row_sums = &cache->row_sums;
  }
  const double sum = ParallelRowSum(height, row_sums, [&](int y) {
    double row_sum = 0.0;
    for (int x = 0; x < width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * width + x;
      const double d = static_cast<double>(disparity[k]) * pixels_per_unit;
      // The source patch sits at x + i + direction * d, i.e. shift = -direction * d.
      const ShiftedZncc z = ShiftedPatchZncc(target_grey, source_grey, x, y, n, -direction * d,
                                             epsilon, dloss_dd != nullptr);
      const double l = PatchMatchingLoss(z.stats.zncc);
      row_sum += l;
      if (loss_map != nullptr) loss_map[k] = static_cast<T>(l);
      // d l / d d = -1/2 dC/dshift * dshift/dd = 1/2 * direction * dC/dshift.
      if (dloss_dd != nullptr) dloss_dd[k] = 0.5 * direction * z.dzncc_dshift;
    }
    return row_sum;
  });
  return sum / static_cast<double>(target_grey.plane_size());
}

#define ZDEPTH_INSTANTIATE(T)                                                                  \
  template double PatchMatchingForward<T>(const Image&, const Image&, View, int, double,       \
                                          const T*, double, T*, PatchMatchingCache*);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth
