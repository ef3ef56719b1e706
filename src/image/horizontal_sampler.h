#ifndef ZDEPTH_SRC_IMAGE_HORIZONTAL_SAMPLER_H_
#define ZDEPTH_SRC_IMAGE_HORIZONTAL_SAMPLER_H_

// The one bilinear sampler of the project. Rectified stereo only ever shifts along a
// row (paper, Eq. 1: x_r = x_l - d, same y), so bilinear sampling [Jaderberg 2015]
// reduces to linear interpolation between the two columns around x on row y.
//
// Border policy: clamp to the edge pixel. A position left of column 0 reads column 0,
// right of column W-1 reads column W-1, and there the sample does not depend on x
// (derivative 0). Positions inside [0, W-1] interpolate between taps
//   i0 = clamp(floor(x), 0, W-2),  i1 = i0 + 1,  t = x - i0,
//   sample = (1 - t) * row[i0] + t * row[i1].
// At an interior integer x the derivative is the right-hand slope row[i0+1] - row[i0].
//
// Templated on the position type T (double, float or ceres::Jet) and on the row's
// element type R, so the same code samples images (Ceres functors, trainer) and
// disparity rows (left-right consistency, Eq. 7).

#include <algorithm>
#include <cassert>
#include <cmath>

#include "src/image/image.h"
#include "src/image/scalar.h"

namespace zdepth {

// x clamped into [0, width - 1]; a clamped position carries no derivative.
template <typename T>
T ClampToRow(const T& x, int width) {
  const double v = ScalarValue(x);
  if (v <= 0.0) return T(0.0);
  if (v >= width - 1) return T(static_cast<double>(width - 1));
  return x;
}

// Left tap i0 for a position already inside [0, width - 1]. Requires width >= 2.
inline int LeftTap(double clamped_x, int width) {
  return std::min(std::max(static_cast<int>(std::floor(clamped_x)), 0), width - 2);
}

// (1 - t) a + t b, written a + (b - a) t so a Jet t carries the slope b - a.
template <typename V, typename T>
T Lerp(const V& a, const V& b, const T& t) {
  return T(a) + (T(b) - T(a)) * t;
}

template <typename T, typename R>
T SampleRow(const R* row, int width, const T& x) {
  assert(width >= 2);
  const T u = ClampToRow(x, width);
  const int i0 = LeftTap(ScalarValue(u), width);
  return Lerp(row[i0], row[i0 + 1], u - T(static_cast<double>(i0)));
}

// sample(I, x, y) on channel c; y is an integer row (rectified pair).
template <typename T>
T Sample(const Image& image, int c, const T& x, int y) {
  return SampleRow(image.row(c, y), image.width, x);
}

// What the backward pass of a sample needs: the taps, their weights (1 - t, t) and
// d sample / d x. For a clamped position the slope is 0 and w0 = 1 on the edge tap.
struct SampleTaps {
  int i0 = 0;
  int i1 = 1;
  double w0 = 1.0;
  double w1 = 0.0;
  bool clamped = false;
};

inline SampleTaps TapsAt(double x, int width) {
  SampleTaps taps;
  const double u = ClampToRow(x, width);
  taps.clamped = (x <= 0.0 || x >= width - 1);
  taps.i0 = LeftTap(u, width);
  taps.i1 = taps.i0 + 1;
  taps.w1 = u - taps.i0;
  taps.w0 = 1.0 - taps.w1;
  return taps;
}

// d SampleRow(row, width, x) / d x, consistent with SampleRow's derivative everywhere.
template <typename R>
double SampleSlope(const R* row, const SampleTaps& taps) {
  return taps.clamped ? 0.0 : static_cast<double>(row[taps.i1]) - static_cast<double>(row[taps.i0]);
}

// Rows outside the image read the edge row (same clamp policy, vertical).
inline int ClampRowIndex(int y, int height) { return std::min(std::max(y, 0), height - 1); }

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_HORIZONTAL_SAMPLER_H_
