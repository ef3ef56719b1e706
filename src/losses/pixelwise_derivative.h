#ifndef ZDEPTH_SRC_LOSSES_PIXELWISE_DERIVATIVE_H_
#define ZDEPTH_SRC_LOSSES_PIXELWISE_DERIVATIVE_H_

// The cache and backward shared by the loss layers whose pixel term l(x, y) depends on
// that pixel's own disparity only (L_PM, L_VR): forward stores d l(x, y) / d d(x, y),
// backward scales it by the upstream gradient of the mean,
//   grad(x, y) += dloss * pixels_per_unit / (H W) * d l(x, y) / d d(x, y).

#include <cstddef>
#include <vector>

#include "src/losses/row_reduction.h"

namespace zdepth {

struct PixelwiseDerivativeCache {
  std::vector<double> dloss_dd;  // (H, W): d l(x, y) / d d(x, y), d in pixels
  std::vector<double> row_sums;  // (H) partial sums of the forward mean
  double pixels_per_unit = 1.0;  // the units of the disparity values (see the layers)

  // Sizes the buffers (no reallocation once sized) and returns dloss_dd.
  double* Prepare(std::size_t pixels, double units) {
    dloss_dd.resize(pixels);
    pixels_per_unit = units;
    return dloss_dd.data();
  }
};

// The forward loop of such a layer: row(y, loss_row, dloss_dd_row) -> the sum of row y
// (loss_row, dloss_dd_row: (W) or null), over the rows in parallel; returns the mean.
// cache null: forward only.
template <typename T, typename Row>
double PixelwiseForward(int width, int height, double pixels_per_unit, T* loss_map,
                        PixelwiseDerivativeCache* cache, const Row& row) {
  const std::size_t w = static_cast<std::size_t>(width), pixels = w * height;
  std::vector<double>* row_sums = ScratchRowSums();
  double* dloss_dd = nullptr;
  if (cache != nullptr) {
    dloss_dd = cache->Prepare(pixels, pixels_per_unit);
    row_sums = &cache->row_sums;
  }
  const double sum = ParallelRowSum(height, row_sums, [&](int y) {
    return row(y, loss_map != nullptr ? loss_map + y * w : nullptr,
               dloss_dd != nullptr ? dloss_dd + y * w : nullptr);
  });
  return sum / static_cast<double>(pixels);
}

// grad (H, W) += dloss * d mean / d disparity.
template <typename T>
void PixelwiseBackward(const PixelwiseDerivativeCache& cache, double dloss, T* grad) {
  const std::ptrdiff_t size = static_cast<std::ptrdiff_t>(cache.dloss_dd.size());
  const double factor = dloss * cache.pixels_per_unit / static_cast<double>(size);
  const double* local = cache.dloss_dd.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < size; ++k) grad[k] += static_cast<T>(factor * local[k]);
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_PIXELWISE_DERIVATIVE_H_
