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

// WarpAbsError and d e / d source_x at a plain-number position, from one set of taps
// (sign(0) taken as 0; the slope is 0 where the sample is clamped).
struct WarpErrorAndSlope {
  double error = 0.0;
  double slope = 0.0;
};

inline WarpErrorAndSlope WarpAbsErrorWithSlope(const Image& source, const double* target_pixel, int y,
                                               double source_x) {
  const SampleTaps taps = TapsAt(source_x, source.width);
  WarpErrorAndSlope out;
  for (int c = 0; c < source.channels; ++c) {
    const float* row = source.row(c, y);
    const double diff = target_pixel[c] - Lerp(static_cast<double>(row[taps.i0]),
                                               static_cast<double>(row[taps.i1]), taps.w1);
    out.error += std::abs(diff);
    out.slope -= SignOf(diff) * SampleSlope(row, taps);
  }
  out.error /= source.channels;
  out.slope /= source.channels;
  return out;
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_WARP_ERROR_H_
