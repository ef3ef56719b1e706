#include "src/losses/ssim_loss.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

#include "src/image/horizontal_sampler.h"
#include "src/image/ssim_window.h"
#include "src/losses/row_reduction.h"

namespace zdepth {

namespace {

constexpr int kMaxChannels = 4;

// Where pixel x of row y samples the source: the shared sampler's taps at x + s d p.
template <typename T>
SampleTaps WarpTaps(const T* disparity, double direction, double pixels_per_unit, int width, int y, int x) {
  const double d = static_cast<double>(disparity[static_cast<std::size_t>(y) * width + x]);
  return TapsAt(static_cast<double>(x) + direction * (d * pixels_per_unit), width);
}

double SampleAt(const float* row, const SampleTaps& taps) {
  return Lerp(static_cast<double>(row[taps.i0]), static_cast<double>(row[taps.i1]), taps.w1);
}

}  // namespace

void CheckSsimImages(const Image& target, const Image& source) {
  if (source.width != target.width || source.height != target.height || source.channels != target.channels ||
      target.channels < 1 || target.channels > kMaxChannels || target.width < 3 || target.height < 3) {
    throw std::invalid_argument("SsimForward: needs two images of one size, at least 3x3, 1-4 channels");
  }
}

template <typename T>
double SsimRow(const Image& target, const Image& source, View view, const T* disparity,
               double pixels_per_unit, int y, T* loss_row, double* coefficient_row) {
  const int width = target.width, height = target.height, channels = target.channels;
  const std::size_t w = static_cast<std::size_t>(width);
  if (loss_row != nullptr) std::fill(loss_row, loss_row + width, T(0));
  if (coefficient_row != nullptr) std::fill(coefficient_row, coefficient_row + SsimCoefficientRow(target), 0.0);
  if (y < kSsimRadius || y >= height - kSsimRadius) return 0.0;
  const double direction = SampleDirection(view);
  // warped[(c * 3 + j) * W + x]: W_c(x, y - 1 + j), the window rows of this centre row.
  thread_local std::vector<double> warped;
  warped.resize(static_cast<std::size_t>(channels) * 3 * w);
  for (int j = 0; j < 3; ++j) {
    const int yy = y - kSsimRadius + j;
    for (int x = 0; x < width; ++x) {
      const SampleTaps taps = WarpTaps(disparity, direction, pixels_per_unit, width, yy, x);
      for (int c = 0; c < channels; ++c) warped[(c * 3 + j) * w + x] = SampleAt(source.row(c, yy), taps);
    }
  }
  const double inv_c = 1.0 / channels;
  double row_sum = 0.0;
  double x_window[kSsimSamples], y_window[kSsimSamples];
  for (int x = kSsimRadius; x < width - kSsimRadius; ++x) {
    double loss = 0.0;
    for (int c = 0; c < channels; ++c) {
      for (int j = 0; j < 3; ++j) {
        const float* t_row = target.row(c, y - kSsimRadius + j);
        const double* w_row = warped.data() + (c * 3 + j) * w;
        for (int i = 0; i < 3; ++i) {
          x_window[3 * j + i] = t_row[x - kSsimRadius + i];
          y_window[3 * j + i] = w_row[x - kSsimRadius + i];
        }
      }
      const SsimLossAndSlopes s = SsimWithSlopes(x_window, y_window);
      loss += s.loss;
      if (coefficient_row != nullptr) {
        double* coefficient = coefficient_row + static_cast<std::size_t>(c) * 3 * w + x;
        coefficient[0] = s.a * inv_c;
        coefficient[w] = s.b * inv_c;
        coefficient[2 * w] = s.c * inv_c;
      }
    }
    loss *= inv_c;
    row_sum += loss;
    if (loss_row != nullptr) loss_row[x] = static_cast<T>(loss);
  }
  return row_sum;
}

template <typename T>
void SsimGatherRow(const Image& target, const Image& source, View view, const T* disparity,
                   double pixels_per_unit, int y, const double* coefficients, double* dsum_dd_row) {
  const int width = target.width, height = target.height, channels = target.channels;
  const std::size_t w = static_cast<std::size_t>(width), coefficient_row = SsimCoefficientRow(target);
  const double direction = SampleDirection(view);
  // The windows containing (x, y) are centred at rows y0..y1 and columns x - 1..x + 1,
  // clipped to the image; border centres have zero coefficients.
  const int y0 = std::max(y - kSsimRadius, 0), y1 = std::min(y + kSsimRadius, height - 1);
  for (int x = 0; x < width; ++x) {
    const SampleTaps taps = WarpTaps(disparity, direction, pixels_per_unit, width, y, x);
    const int x0 = std::max(x - kSsimRadius, 0), x1 = std::min(x + kSsimRadius, width - 1);
    double dsum = 0.0;
    for (int c = 0; c < channels; ++c) {
      const float* s_row = source.row(c, y);
      const double slope = SampleSlope(s_row, taps);
      if (slope == 0.0) continue;
      double a = 0.0, b = 0.0, k = 0.0;
      for (int yy = y0; yy <= y1; ++yy) {
        const double* coefficient = coefficients + yy * coefficient_row + static_cast<std::size_t>(c) * 3 * w;
        for (int xx = x0; xx <= x1; ++xx) {
          a += coefficient[xx];
          b += coefficient[w + xx];
          k += coefficient[2 * w + xx];
        }
      }
      const double dl_dwarped = a + b * SampleAt(s_row, taps) + k * static_cast<double>(target.row(c, y)[x]);
      dsum += dl_dwarped * slope;
    }
    dsum_dd_row[x] = direction * dsum;
  }
}

template <typename T>
double SsimForward(const Image& target, const Image& source, View view, const T* disparity,
                   double pixels_per_unit, T* loss_map, SsimCache* cache) {
  CheckSsimImages(target, source);
  const int width = target.width, height = target.height;
  const std::size_t w = static_cast<std::size_t>(width), row_size = SsimCoefficientRow(target);
  std::vector<double>* row_sums = ScratchRowSums();
  double* coefficients = nullptr;
  if (cache != nullptr) {
    cache->coefficients.resize(row_size * height);
    cache->dsum_dd.resize(w * height);
    cache->pixels_per_unit = pixels_per_unit;
    cache->count = static_cast<double>(width - 2) * (height - 2);
    coefficients = cache->coefficients.data();
    row_sums = &cache->row_sums;
  }
  const double sum = ParallelRowSum(height, row_sums, [&](int y) {
    return SsimRow(target, source, view, disparity, pixels_per_unit, y,
                   loss_map != nullptr ? loss_map + y * w : nullptr,
                   coefficients != nullptr ? coefficients + y * row_size : nullptr);
  });
  if (cache != nullptr) {
    double* dsum_dd = cache->dsum_dd.data();
#pragma omp parallel for schedule(static)
    for (int y = 0; y < height; ++y) {
      SsimGatherRow(target, source, view, disparity, pixels_per_unit, y, coefficients, dsum_dd + y * w);
    }
  }
  return sum / (static_cast<double>(width - 2) * (height - 2));
}

template <typename T>
void SsimBackward(const SsimCache& cache, double dloss, T* grad_disparity) {
  const std::ptrdiff_t size = static_cast<std::ptrdiff_t>(cache.dsum_dd.size());
  const double factor = dloss * cache.pixels_per_unit / cache.count;
  const double* local = cache.dsum_dd.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < size; ++k) grad_disparity[k] += static_cast<T>(factor * local[k]);
}

#define ZDEPTH_INSTANTIATE(T)                                                                          \
  template double SsimForward<T>(const Image&, const Image&, View, const T*, double, T*, SsimCache*); \
  template void SsimBackward<T>(const SsimCache&, double, T*);                                         \
  template double SsimRow<T>(const Image&, const Image&, View, const T*, double, int, T*, double*);    \
  template void SsimGatherRow<T>(const Image&, const Image&, View, const T*, double, int, const double*, double*);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth
