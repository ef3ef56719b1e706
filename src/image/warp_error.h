#ifndef ZDEPTH_SRC_IMAGE_WARP_ERROR_H_
#define ZDEPTH_SRC_IMAGE_WARP_ERROR_H_

// The pixel-wise photometric error of a backward warp (paper, Eq. 5 and the L1 loss
// the paper compares ZNCC against):
//
//   e(x, y) = (1/C) sum_c | target_c(x, y) - source_c(source_x, y) |
//
// with source_c read by the shared horizontal sampler. Written once for the Ceres
// functors and the trainer.

#include <cmath>
#include <vector>

#include "src/image/horizontal_sampler.h"
#include "src/image/image.h"
#include "src/image/scalar.h"

namespace zdepth {

// The C values of image at (x, y), as constants for a functor.
inline std::vector<double> PixelValues(const Image& image, int x, int y) {
  std::vector<double> v(image.channels);
  for (int c = 0; c < image.channels; ++c) v[c] = image.at(c, y, x);
  return v;
}

template <typename T>
T WarpAbsError(const Image& source, const double* target_pixel, int y, const T& source_x) {
  using std::abs;
  T sum(0.0);
  for (int c = 0; c < source.channels; ++c) {
    sum += abs(T(target_pixel[c]) - Sample(source, c, source_x, y));
  }
  return sum / T(static_cast<double>(source.channels));
}

// d e / d source_x for WarpAbsError at a plain-number position (sign(0) taken as 0).
inline double WarpAbsErrorSlope(const Image& source, const double* target_pixel, int y,
                                double source_x) {
  const SampleTaps taps = TapsAt(source_x, source.width);
  double g = 0.0;
  for (int c = 0; c < source.channels; ++c) {
    const float* row = source.row(c, y);
    const double diff = target_pixel[c] - (taps.w0 * row[taps.i0] + taps.w1 * row[taps.i1]);
    g -= SignOf(diff) * SampleSlope(row, taps);
  }
  return g / source.channels;
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_WARP_ERROR_H_
