#include "src/losses/lr_consistency_loss.h"

#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "src/image/horizontal_sampler.h"
#include "src/image/scalar.h"
#include "src/losses/row_reduction.h"

namespace zdepth {

template <typename T>
double LrConsistencyRow(View view, int width, const T* disparity, const T* other,
                        double pixels_per_unit, int y, T* loss_row, LrConsistencyCache::Pixel* out_row) {
  const double direction = SampleDirection(view);
  const T* other_row = other + static_cast<std::size_t>(y) * width;
  double row_sum = 0.0;
  for (int x = 0; x < width; ++x) {
    const std::size_t k = static_cast<std::size_t>(y) * width + x;
    const double d = static_cast<double>(disparity[k]) * pixels_per_unit;
    const SampleTaps taps = TapsAt(static_cast<double>(x) + direction * d, width);
    const double o0 = static_cast<double>(other_row[taps.i0]) * pixels_per_unit;
    const double o1 = static_cast<double>(other_row[taps.i1]) * pixels_per_unit;
    const double r = d - Lerp(o0, o1, taps.w1);
    row_sum += std::abs(r);
    if (loss_row != nullptr) loss_row[x] = static_cast<T>(std::abs(r));
    if (out_row != nullptr) {
      const double sign = SignOf(r);
      const double slope = taps.clamped ? 0.0 : o1 - o0;
      out_row[x].dself = sign * (1.0 - direction * slope);
      out_row[x].dother0 = -sign * taps.w0;
      out_row[x].dother1 = -sign * taps.w1;
      out_row[x].i0 = taps.i0;
    }
  }
  return row_sum;
}

template <typename T>
void LrConsistencyBackwardRow(const LrConsistencyCache::Pixel* row, int width, int y, double factor,
                              T* grad_disparity, T* grad_other) {
  T* self_row = grad_disparity + static_cast<std::size_t>(y) * width;
  T* other_row = grad_other + static_cast<std::size_t>(y) * width;
  for (int x = 0; x < width; ++x) {
    self_row[x] += static_cast<T>(factor * row[x].dself);
    other_row[row[x].i0] += static_cast<T>(factor * row[x].dother0);
    other_row[row[x].i0 + 1] += static_cast<T>(factor * row[x].dother1);
  }
}

template <typename T>
double LrConsistencyForward(View view, int width, int height, const T* disparity, const T* other,
                            double pixels_per_unit, T* loss_map, LrConsistencyCache* cache) {
  if (width < 2 || height < 1) throw std::invalid_argument("LrConsistencyForward: needs width >= 2");
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<double>* row_sums = ScratchRowSums();
  LrConsistencyCache::Pixel* out = nullptr;
  if (cache != nullptr) {
    cache->width = width;
    cache->height = height;
    cache->pixels_per_unit = pixels_per_unit;
    cache->pixels.resize(pixels);
    out = cache->pixels.data();
    row_sums = &cache->row_sums;
  }
  const double sum = ParallelRowSum(height, row_sums, [&](int y) {
    const std::size_t row = static_cast<std::size_t>(y) * width;
    return LrConsistencyRow(view, width, disparity, other, pixels_per_unit, y,
                            loss_map != nullptr ? loss_map + row : nullptr, out != nullptr ? out + row : nullptr);
  });
  return sum / static_cast<double>(pixels);
}

template <typename T>
void LrConsistencyBackward(const LrConsistencyCache& cache, double dloss, T* grad_disparity,
                           T* grad_other) {
  const int width = cache.width, height = cache.height;
  const double factor =
      dloss * cache.pixels_per_unit / (static_cast<double>(width) * static_cast<double>(height));
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y) {
    LrConsistencyBackwardRow(cache.pixels.data() + static_cast<std::size_t>(y) * width, width, y, factor,
                             grad_disparity, grad_other);
  }
}

#define ZDEPTH_INSTANTIATE(T)                                                                      \
  template double LrConsistencyForward<T>(View, int, int, const T*, const T*, double, T*,          \
                                          LrConsistencyCache*);                                    \
  template void LrConsistencyBackward<T>(const LrConsistencyCache&, double, T*, T*);               \
  template double LrConsistencyRow<T>(View, int, const T*, const T*, double, int, T*,              \
                                      LrConsistencyCache::Pixel*);                                 \
  template void LrConsistencyBackwardRow<T>(const LrConsistencyCache::Pixel*, int, int, double, T*, \
                                            T*);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth
