#include "src/losses/disparity_smoothness_loss.h"

#include <cmath>
#include <cstddef>

#include "src/image/scalar.h"
#include "src/losses/row_reduction.h"

namespace zdepth {

EdgeWeightMaps ComputeEdgeWeightMaps(const Image& image) {
  EdgeWeightMaps maps;
  maps.width = image.width;
  maps.height = image.height;
  maps.x.assign(image.plane_size(), 0.0);
  maps.y.assign(image.plane_size(), 0.0);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * image.width + x;
      if (x + 1 < image.width) maps.x[k] = EdgeWeight(image, x, y, Axis::kX);
      if (y + 1 < image.height) maps.y[k] = EdgeWeight(image, x, y, Axis::kY);
    }
  }
  return maps;
}

template <typename T>
double DisparitySmoothnessForward(const EdgeWeightMaps& weights, const T* disparity,
                                  double pixels_per_unit, T* loss_map, SmoothnessCache* cache) {
  const int width = weights.width, height = weights.height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<double>* row_sums = ScratchRowSums();
  double* dx = nullptr;
  double* dy = nullptr;
  if (cache != nullptr) {
    cache->width = width;
    cache->height = height;
    cache->pixels_per_unit = pixels_per_unit;
    cache->dx.resize(pixels);
    cache->dy.resize(pixels);
    dx = cache->dx.data();
    dy = cache->dy.data();
    row_sums = &cache->row_sums;
  }
  const double sum = ParallelRowSum(height, row_sums, [&](int y) {
    double row_sum = 0.0;
    for (int x = 0; x < width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * width + x;
      const double d = static_cast<double>(disparity[k]) * pixels_per_unit;
      double l = 0.0, gx = 0.0, gy = 0.0;
      if (x + 1 < width) {
        const double diff = static_cast<double>(disparity[k + 1]) * pixels_per_unit - d;
        l += std::abs(diff) * weights.x[k];
        gx = SignOf(diff) * weights.x[k];
      }
      if (y + 1 < height) {
        const double diff = static_cast<double>(disparity[k + width]) * pixels_per_unit - d;
        l += std::abs(diff) * weights.y[k];
        gy = SignOf(diff) * weights.y[k];
      }
      row_sum += l;
      if (loss_map != nullptr) loss_map[k] = static_cast<T>(l);
      if (dx != nullptr) {
        dx[k] = gx;
        dy[k] = gy;
      }
    }
    return row_sum;
  });
  return sum / static_cast<double>(pixels);
}

// Gathered per pixel (it is the neighbour of (x-1, y) and (x, y-1)), so that each
// thread writes only its own rows.
template <typename T>
void DisparitySmoothnessBackward(const SmoothnessCache& cache, double dloss, T* grad_disparity) {
  const int width = cache.width, height = cache.height;
  const double factor =
      dloss * cache.pixels_per_unit / (static_cast<double>(width) * static_cast<double>(height));
  const double* dx = cache.dx.data();
  const double* dy = cache.dy.data();
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * width + x;
      double g = -dx[k] - dy[k];
      if (x > 0) g += dx[k - 1];
      if (y > 0) g += dy[k - width];
      grad_disparity[k] += static_cast<T>(factor * g);
    }
  }
}

#define ZDEPTH_INSTANTIATE(T)                                                                     \
  template double DisparitySmoothnessForward<T>(const EdgeWeightMaps&, const T*, double, T*,      \
                                                SmoothnessCache*);                                \
  template void DisparitySmoothnessBackward<T>(const SmoothnessCache&, double, T*);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth
