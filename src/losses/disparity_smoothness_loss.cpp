#include "src/losses/disparity_smoothness_loss.h"

#include <cmath>
#include <cstddef>

#include "src/image/scalar.h"
#include "src/losses/row_reduction.h"

namespace zdepth {

void ComputeEdgeWeightMaps(const Image& image, EdgeWeightMaps* maps) {
  maps->width = image.width;
  maps->height = image.height;
  maps->x.resize(image.plane_size());
  maps->y.resize(image.plane_size());
  double* wx = maps->x.data();
  double* wy = maps->y.data();
  // Serial: a few ms per pair; a trainer builds its items' pyramids in parallel.
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * image.width + x;
      wx[k] = x + 1 < image.width ? EdgeWeight(image, x, y, Axis::kX) : 0.0;
      wy[k] = y + 1 < image.height ? EdgeWeight(image, x, y, Axis::kY) : 0.0;
    }
  }
}

EdgeWeightMaps ComputeEdgeWeightMaps(const Image& image) {
  EdgeWeightMaps maps;
  ComputeEdgeWeightMaps(image, &maps);
  return maps;
}

template <typename T>
double DisparitySmoothnessRow(const EdgeWeightMaps& weights, const T* disparity,
                              double pixels_per_unit, int y, T* loss_row) {
  const int width = weights.width, height = weights.height;
  double row_sum = 0.0;
  for (int x = 0; x < width; ++x) {
    const std::size_t k = static_cast<std::size_t>(y) * width + x;
    const double d = static_cast<double>(disparity[k]) * pixels_per_unit;
    double l = 0.0;
    if (x + 1 < width) l += std::abs(static_cast<double>(disparity[k + 1]) * pixels_per_unit - d) * weights.x[k];
    if (y + 1 < height) l += std::abs(static_cast<double>(disparity[k + width]) * pixels_per_unit - d) * weights.y[k];
    row_sum += l;
    if (loss_row != nullptr) loss_row[x] = static_cast<T>(l);
  }
  return row_sum;
}

template <typename T>
void DisparitySmoothnessBackwardRow(const EdgeWeightMaps& weights, const T* disparity,
                                    double pixels_per_unit, int y, double factor, T* grad_disparity) {
  const int width = weights.width, height = weights.height;
  const auto at = [&](std::size_t k) { return static_cast<double>(disparity[k]) * pixels_per_unit; };
  for (int x = 0; x < width; ++x) {
    const std::size_t k = static_cast<std::size_t>(y) * width + x;
    const double d = at(k);
    double g = 0.0;
    if (x + 1 < width) g -= SignOf(at(k + 1) - d) * weights.x[k];
    if (x > 0) g += SignOf(d - at(k - 1)) * weights.x[k - 1];
    if (y + 1 < height) g -= SignOf(at(k + width) - d) * weights.y[k];
    if (y > 0) g += SignOf(d - at(k - width)) * weights.y[k - width];
    grad_disparity[k] += static_cast<T>(factor * g);
  }
}

template <typename T>
double DisparitySmoothnessForward(const EdgeWeightMaps& weights, const T* disparity,
                                  double pixels_per_unit, T* loss_map) {
  const double sum = ParallelRowSum(weights.height, ScratchRowSums(), [&](int y) {
    return DisparitySmoothnessRow(weights, disparity, pixels_per_unit, y,
                                  loss_map != nullptr ? loss_map + static_cast<std::size_t>(y) * weights.width : nullptr);
  });
  return sum / (static_cast<double>(weights.width) * weights.height);
}

template <typename T>
void DisparitySmoothnessBackward(const EdgeWeightMaps& weights, const T* disparity,
                                 double pixels_per_unit, double dloss, T* grad_disparity) {
  const double factor = dloss * pixels_per_unit / (static_cast<double>(weights.width) * weights.height);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < weights.height; ++y) {
    DisparitySmoothnessBackwardRow(weights, disparity, pixels_per_unit, y, factor, grad_disparity);
  }
}

#define ZDEPTH_INSTANTIATE(T)                                                                        \
  template double DisparitySmoothnessForward<T>(const EdgeWeightMaps&, const T*, double, T*);        \
  template void DisparitySmoothnessBackward<T>(const EdgeWeightMaps&, const T*, double, double, T*); \
  template double DisparitySmoothnessRow<T>(const EdgeWeightMaps&, const T*, double, int, T*);       \
  template void DisparitySmoothnessBackwardRow<T>(const EdgeWeightMaps&, const T*, double, int,      \
                                                  double, T*);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth
