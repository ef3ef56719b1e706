#ifndef ZDEPTH_SRC_LOSSES_PIXELWISE_DERIVATIVE_H_
#define ZDEPTH_SRC_LOSSES_PIXELWISE_DERIVATIVE_H_

// The cache and backward shared by the loss layers whose pixel term l(x, y) depends on
// that pixel's own disparity only (L_PM, L_VR): forward stores d l(x, y) / d d(x, y),
// backward scales it by the upstream gradient of the mean,
//   grad(x, y) += dloss * pixels_per_unit / (H W) * d l(x, y) / d d(x, y).

#include <cstddef>
#include <vector>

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
