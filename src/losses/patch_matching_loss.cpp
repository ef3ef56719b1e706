#include "src/losses/patch_matching_loss.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "src/image/patch_statistics.h"

namespace zdepth {

template <typename T>
double PatchMatchingRow(const Image& target_grey, const Image& source_grey, View view, int patch_size,
                        double epsilon, const T* disparity, double pixels_per_unit, int y,
                        T* loss_row, double* dloss_dd_row) {
  const int width = target_grey.width;
  const double direction = SampleDirection(view);
  double row_sum = 0.0;
  double shift[kZnccLanes];
  ShiftedZncc z[kZnccLanes];
  for (int x0 = 0; x0 < width; x0 += kZnccLanes) {
    const int lanes = std::min(kZnccLanes, width - x0);
    const std::size_t k0 = static_cast<std::size_t>(y) * width + x0;
    // The source patch sits at x + i + direction * d, i.e. shift = -direction * d.
    for (int p = 0; p < lanes; ++p) shift[p] = -direction * (static_cast<double>(disparity[k0 + p]) * pixels_per_unit);
    ShiftedPatchZnccBlock(target_grey, source_grey, x0, y, patch_size, lanes, shift, epsilon,
                          dloss_dd_row != nullptr, z);
    for (int p = 0; p < lanes; ++p) {
      const double l = PatchMatchingLoss(z[p].stats.zncc);
      row_sum += l;
      if (loss_row != nullptr) loss_row[x0 + p] = static_cast<T>(l);
      // d l / d d = -1/2 dC/dshift * dshift/dd = 1/2 * direction * dC/dshift.
      if (dloss_dd_row != nullptr) dloss_dd_row[x0 + p] = 0.5 * direction * z[p].dzncc_dshift;
    }
  }
  return row_sum;
}

template <typename T>
double PatchMatchingForward(const Image& target_grey, const Image& source_grey, View view,
                            int patch_size, double epsilon, const T* disparity,
                            double pixels_per_unit, T* loss_map, PatchMatchingCache* cache) {
  if (source_grey.width != target_grey.width || source_grey.height != target_grey.height ||
      target_grey.channels != 1 || source_grey.channels != 1 || target_grey.width < 2) {
    throw std::invalid_argument("PatchMatchingForward: needs two grey images of one size, width >= 2");
  }
  if (patch_size < 1 || patch_size % 2 == 0 || patch_size > kMaxPatchSize) {
    throw std::invalid_argument("PatchMatchingForward: patch size must be odd, 1.." +
                                std::to_string(kMaxPatchSize));
  }
  return PixelwiseForward(target_grey.width, target_grey.height, pixels_per_unit, loss_map, cache,
                          [&](int y, T* loss_row, double* dloss_dd_row) {
                            return PatchMatchingRow(target_grey, source_grey, view, patch_size, epsilon,
                                                    disparity, pixels_per_unit, y, loss_row, dloss_dd_row);
                          });
}

#define ZDEPTH_INSTANTIATE(T)                                                                  \
  template double PatchMatchingForward<T>(const Image&, const Image&, View, int, double,       \
                                          const T*, double, T*, PatchMatchingCache*);          \
  template double PatchMatchingRow<T>(const Image&, const Image&, View, int, double, const T*,  \
                                      double, int, T*, double*);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth
