#ifndef ZDEPTH_SRC_IMAGE_PATCH_STATISTICS_H_
#define ZDEPTH_SRC_IMAGE_PATCH_STATISTICS_H_

// Patch gathering and the regularised ZNCC of the paper's patch matching loss
// (Eq. 3-4), written once for the Ceres functor (ZnccPatchCost) and the trainer.
//
// With a_k = l_k - mean(l), b_k = r_k - mean(r) over the n*n samples of a patch,
//   cov = sum(a b) / n^2,  var_l = sum(a^2) / n^2,  var_r = sum(b^2) / n^2,
//   C   = (cov - eps) / (sqrt(var_l var_r + delta) + eps)                    (Eq. 3)
//   L_PM = 1 - (1 + C) / 2                                                   (Eq. 4)
// For eps -> 0 this is the paper's ZNCC. eps (intensity^2, default 1e-6: an intensity
// standard deviation of 1e-3, a quarter of a grey level) makes a patch with no
// variance uninformative rather than undefined: C = -1, L_PM = 1, confidence
// 1 - L_PM = 0, and no NaN. Cauchy-Schwarz (|cov| <= sqrt(var_l var_r)) keeps C in
// [-1, 1), so L_PM stays in (0, 1]. delta (1e-30) only keeps the derivative of the
// square root finite at var_l var_r = 0; it never changes the value measurably.

#include <array>
#include <cassert>
#include <cmath>

#include "src/image/horizontal_sampler.h"
#include "src/image/image.h"

namespace zdepth {

constexpr double kZnccEpsilon = 1e-6;
constexpr double kZnccSqrtFloor = 1e-30;
constexpr int kMaxPatchSize = 15;
constexpr int kMaxPatchSamples = kMaxPatchSize * kMaxPatchSize;

// Samples of channel c on the n x n patch centred at (x - shift, y), row-major:
//   out[(j + r) * n + (i + r)] = sample(I, x + i - shift, clamp(y + j)),  r = n / 2.
// Every sample is shifted by the same centre disparity (fronto-parallel patch).
template <typename T>
void GatherPatch(const Image& image, int c, int x, int y, int n, const T& shift, T* out) {
  assert(n % 2 == 1 && n <= kMaxPatchSize);
  const int r = n / 2;
  for (int j = -r; j <= r; ++j) {
    const float* row = image.row(c, ClampRowIndex(y + j, image.height));
    for (int i = -r; i <= r; ++i) {
      out[(j + r) * n + (i + r)] = SampleRow(row, image.width, T(static_cast<double>(x + i)) - shift);
    }
  }
}

template <typename T>
struct ZnccStatistics {
  T cov;
  T var_l;
  T var_r;
  T norm;  // sqrt(var_l var_r + delta) + eps
  T zncc;  // C of Eq. 3
};

// left: count constants (double or float); right: count values of type T.
template <typename L, typename T>
ZnccStatistics<T> ComputeZncc(const L* left, const T* right, int count, double eps = kZnccEpsilon) {
  double mean_l = 0.0;
  T mean_r(0.0);
  for (int k = 0; k < count; ++k) {
    mean_l += static_cast<double>(left[k]);
    mean_r += right[k];
  }
  const double inv = 1.0 / count;
  mean_l *= inv;
  mean_r *= T(inv);
  ZnccStatistics<T> s{T(0.0), T(0.0), T(0.0), T(0.0), T(0.0)};
  for (int k = 0; k < count; ++k) {
    const T a = T(static_cast<double>(left[k]) - mean_l);
    const T b = right[k] - mean_r;
    s.cov += a * b;
    s.var_l += a * a;
    s.var_r += b * b;
  }
  s.cov *= T(inv);
  s.var_l *= T(inv);
  s.var_r *= T(inv);
  using std::sqrt;
  s.norm = sqrt(s.var_l * s.var_r + T(kZnccSqrtFloor)) + T(eps);
  s.zncc = (s.cov - T(eps)) / s.norm;
  return s;
}

// Eq. 4 for one pixel: the patch matching loss from the correlation C.
template <typename T>
T PatchMatchingLoss(const T& zncc) {
  return T(1.0) - (T(1.0) + zncc) / T(2.0);
}

// Gathers what the analytic backward of a shifted patch needs, for a plain-number shift:
// values[k] as GatherPatch, slopes[k] = d values[k] / d position (SampleSlope: 0 where
// the sample is clamped at the row's ends), so d values[k] / d shift = -slopes[k].
inline void GatherPatchWithSlopes(const Image& image, int c, int x, int y, int n, double shift,
                                  double* values, double* slopes) {
  assert(n % 2 == 1 && n <= kMaxPatchSize);
  const int r = n / 2;
  for (int j = -r; j <= r; ++j) {
    const float* row = image.row(c, ClampRowIndex(y + j, image.height));
    for (int i = -r; i <= r; ++i) {
      const SampleTaps taps = TapsAt(static_cast<double>(x + i) - shift, image.width);
      const int k = (j + r) * n + (i + r);
      values[k] = Lerp(static_cast<double>(row[taps.i0]), static_cast<double>(row[taps.i1]), taps.w1);
      slopes[k] = SampleSlope(row, taps);
    }
  }
}

// dC/dright[k] for ComputeZncc, from the forward statistics. With a_k, b_k as above:
//   dcov/dr_k = a_k / n^2 (sum a = 0),  dvar_r/dr_k = 2 b_k / n^2,
//   dC/dr_k = [a_k / n^2 - C * var_l * b_k / (n^2 sqrt(var_l var_r + delta))] / norm
//           = (a_k - c_var_over_root * b_k) * scale.
struct ZnccGradientCoefficients {
  double mean_l = 0.0;
  double mean_r = 0.0;
  double c_var_over_root = 0.0;  // C var_l / sqrt(var_l var_r + delta)
  double scale = 0.0;            // 1 / (n^2 norm)
};

template <typename L, typename R, typename S>
ZnccGradientCoefficients ZnccGradientCoefficientsOf(const L* left, const R* right, int count,
                                                    const ZnccStatistics<S>& s) {
  ZnccGradientCoefficients g;
  for (int k = 0; k < count; ++k) {
    g.mean_l += static_cast<double>(left[k]);
    g.mean_r += static_cast<double>(right[k]);
  }
  const double inv = 1.0 / count;
  g.mean_l *= inv;
  g.mean_r *= inv;
  const double var_l = static_cast<double>(s.var_l);
  const double root = std::sqrt(var_l * static_cast<double>(s.var_r) + kZnccSqrtFloor);
  g.c_var_over_root = static_cast<double>(s.zncc) * var_l / root;
  g.scale = inv / static_cast<double>(s.norm);
  return g;
}

template <typename L, typename R, typename S, typename G>
void ZnccBackward(const L* left, const R* right, int count, const ZnccStatistics<S>& s,
                  G* dzncc_dright) {
  const ZnccGradientCoefficients g = ZnccGradientCoefficientsOf(left, right, count, s);
  for (int k = 0; k < count; ++k) {
    const double a = static_cast<double>(left[k]) - g.mean_l;
    const double b = static_cast<double>(right[k]) - g.mean_r;
    dzncc_dright[k] = static_cast<G>((a - g.c_var_over_root * b) * g.scale);
  }
}

// sum_k dC/dright[k] * direction[k]: the derivative of C along a change of every right
// sample, e.g. direction = d right / d disparity, without storing the n^2 gradient.
template <typename L, typename R, typename S>
double ZnccDirectionalDerivative(const L* left, const R* right, int count, const ZnccStatistics<S>& s,
                                 const double* direction) {
  const ZnccGradientCoefficients g = ZnccGradientCoefficientsOf(left, right, count, s);
  double along_a = 0.0, along_b = 0.0;
  for (int k = 0; k < count; ++k) {
    along_a += (static_cast<double>(left[k]) - g.mean_l) * direction[k];
    along_b += (static_cast<double>(right[k]) - g.mean_r) * direction[k];
  }
  return (along_a - g.c_var_over_root * along_b) * g.scale;
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_PATCH_STATISTICS_H_
