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

#include <algorithm>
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

// The statistics from the centred sums sum(a b), sum(a^2), sum(b^2) over count samples.
template <typename T>
ZnccStatistics<T> ZnccFromCentredSums(const T& sum_ab, const T& sum_aa, const T& sum_bb, int count,
                                      double eps) {
  const double inv = 1.0 / count;
  ZnccStatistics<T> s{sum_ab * T(inv), sum_aa * T(inv), sum_bb * T(inv), T(0.0), T(0.0)};
  using std::sqrt;
  s.norm = sqrt(s.var_l * s.var_r + T(kZnccSqrtFloor)) + T(eps);
  s.zncc = (s.cov - T(eps)) / s.norm;
  return s;
}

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
  T sum_ab(0.0), sum_aa(0.0), sum_bb(0.0);
  for (int k = 0; k < count; ++k) {
    const T a = T(static_cast<double>(left[k]) - mean_l);
    const T b = right[k] - mean_r;
    sum_ab += a * b;
    sum_aa += a * a;
    sum_bb += b * b;
  }
  return ZnccFromCentredSums(sum_ab, sum_aa, sum_bb, count, eps);
}

// Eq. 4 for one pixel: the patch matching loss from the correlation C.
template <typename T>
T PatchMatchingLoss(const T& zncc) {
  return T(1.0) - (T(1.0) + zncc) / T(2.0);
}

// dC/dright[k] for ComputeZncc, from the forward statistics (the chain rule of
// ShiftedPatchZnccBlock below). With a_k, b_k as above:
//   dcov/dr_k = a_k / n^2 (sum a = 0),  dvar_r/dr_k = 2 b_k / n^2,
//   dC/dr_k = [a_k / n^2 - C * var_l * b_k / (n^2 sqrt(var_l var_r + delta))] / norm
//           = (a_k - c_var_over_root * b_k) * scale.
struct ZnccGradientCoefficients {
  double c_var_over_root = 0.0;  // C var_l / sqrt(var_l var_r + delta)
  double scale = 0.0;            // 1 / (n^2 norm)
};

template <typename S>
ZnccGradientCoefficients ZnccGradientCoefficientsOf(const ZnccStatistics<S>& s, int count) {
  const double var_l = static_cast<double>(s.var_l);
  const double root = std::sqrt(var_l * static_cast<double>(s.var_r) + kZnccSqrtFloor);
  return {static_cast<double>(s.zncc) * var_l / root, 1.0 / (count * static_cast<double>(s.norm))};
}

// The trainer's fused form of GatherPatch (target at shift 0, source at `shift`) +
// ComputeZncc + the chain rule through the sampler, for a plain-number shift:
//   zncc = C(T(N_{x,y}), S(N_{x - shift, y})),
//   dzncc_dshift = sum_k dC/ds_k * d s_k / d shift = -sum_k dC/ds_k * slope_k,
// slope_k = SampleSlope (0 where a sample is clamped at the row's ends). Same sample
// positions, taps and clamping as GatherPatch, and the same two passes (means, then
// centred sums in sample order) as ComputeZncc, so the values agree with the functor's
// to rounding. Computed for a block of up to kZnccLanes pixels of one row at once (SIMD
// over pixels, one lane each; the taps of a patch column are shared by its n rows).
struct ShiftedZncc {
  ZnccStatistics<double> stats;
  double dzncc_dshift = 0.0;  // 0 unless requested
};

constexpr int kZnccLanes = 8;

// Pixels (x0 + p, y) for p < lanes (lanes <= kZnccLanes), shift[p] each; N: the patch
// size as a compile-time constant (fully unrolled loops).
template <int N>
void ShiftedPatchZnccBlock(const Image& target, const Image& source, int x0, int y, int lanes,
                           const double* shift, double eps, bool derivative, ShiftedZncc* out) {
  static_assert(N % 2 == 1 && N <= kMaxPatchSize, "odd patch size up to kMaxPatchSize");
  assert(target.width == source.width && source.width >= 2 && lanes >= 1 && lanes <= kZnccLanes);
  constexpr int L = kZnccLanes, r = N / 2, count = N * N;
  constexpr double inv = 1.0 / count;
  const int width = source.width;
  // Per patch column i and lane p: the target column, the source taps and weight, and
  // whether the sample is clamped (no slope). Lanes past `lanes` repeat the last pixel.
  alignas(64) int column[N][L], tap[N][L];
  alignas(64) double t[N][L], unclamped[N][L], sh[L];
  for (int p = 0; p < L; ++p) sh[p] = shift[std::min(p, lanes - 1)];
  for (int i = 0; i < N; ++i) {
    for (int p = 0; p < L; ++p) {
      const int x = x0 + std::min(p, lanes - 1) + i - r;
      column[i][p] = std::min(std::max(x, 0), width - 1);  // the target at integer x + i
      const SampleTaps taps = TapsAt(static_cast<double>(x) - sh[p], width);
      tap[i][p] = taps.i0;
      t[i][p] = taps.w1;
      unclamped[i][p] = taps.clamped ? 0.0 : 1.0;
    }
  }
  alignas(64) double l[count][L], s[count][L], slope[count][L];
  alignas(64) double sum_l[L] = {}, sum_s[L] = {};
  for (int j = 0; j < N; ++j) {
    const int yy = ClampRowIndex(y + j - r, target.height);
    const float* target_row = target.row(0, yy);
    const float* source_row = source.row(0, yy);
    for (int i = 0; i < N; ++i) {
      const int k = j * N + i;
#pragma omp simd
      for (int p = 0; p < L; ++p) {
        const double a0 = source_row[tap[i][p]], a1 = source_row[tap[i][p] + 1];
        l[k][p] = target_row[column[i][p]];
        s[k][p] = a0 + (a1 - a0) * t[i][p];  // Lerp
        slope[k][p] = unclamped[i][p] * (a1 - a0);
        sum_l[p] += l[k][p];
        sum_s[p] += s[k][p];
      }
    }
  }
  alignas(64) double mean_l[L], mean_s[L];
  alignas(64) double sum_ab[L] = {}, sum_aa[L] = {}, sum_bb[L] = {}, sum_ag[L] = {}, sum_bg[L] = {};
#pragma omp simd
  for (int p = 0; p < L; ++p) {
    mean_l[p] = sum_l[p] * inv;
    mean_s[p] = sum_s[p] * inv;
  }
  for (int k = 0; k < count; ++k) {
#pragma omp simd
    for (int p = 0; p < L; ++p) {
      const double a = l[k][p] - mean_l[p], b = s[k][p] - mean_s[p];
      sum_ab[p] += a * b;
      sum_aa[p] += a * a;
      sum_bb[p] += b * b;
      sum_ag[p] += a * slope[k][p];
      sum_bg[p] += b * slope[k][p];
    }
  }
  for (int p = 0; p < lanes; ++p) {
    out[p].stats = ZnccFromCentredSums(sum_ab[p], sum_aa[p], sum_bb[p], count, eps);
    out[p].dzncc_dshift = 0.0;
    if (derivative) {
      const ZnccGradientCoefficients g = ZnccGradientCoefficientsOf(out[p].stats, count);
      out[p].dzncc_dshift = -(sum_ag[p] - g.c_var_over_root * sum_bg[p]) * g.scale;
    }
  }
}

// The block form for any odd n in 1..kMaxPatchSize.
inline void ShiftedPatchZnccBlock(const Image& target, const Image& source, int x0, int y, int n,
                                  int lanes, const double* shift, double eps, bool derivative,
                                  ShiftedZncc* out) {
  switch (n) {
    case 1: return ShiftedPatchZnccBlock<1>(target, source, x0, y, lanes, shift, eps, derivative, out);
    case 3: return ShiftedPatchZnccBlock<3>(target, source, x0, y, lanes, shift, eps, derivative, out);
    case 5: return ShiftedPatchZnccBlock<5>(target, source, x0, y, lanes, shift, eps, derivative, out);
    case 7: return ShiftedPatchZnccBlock<7>(target, source, x0, y, lanes, shift, eps, derivative, out);
    case 9: return ShiftedPatchZnccBlock<9>(target, source, x0, y, lanes, shift, eps, derivative, out);
    case 11: return ShiftedPatchZnccBlock<11>(target, source, x0, y, lanes, shift, eps, derivative, out);
    case 13: return ShiftedPatchZnccBlock<13>(target, source, x0, y, lanes, shift, eps, derivative, out);
    case 15: return ShiftedPatchZnccBlock<15>(target, source, x0, y, lanes, shift, eps, derivative, out);
    default: assert(false && "patch size must be odd, 1..15");
  }
}

// One pixel (x, y).
inline ShiftedZncc ShiftedPatchZncc(const Image& target, const Image& source, int x, int y, int n,
                                    double shift, double eps, bool derivative) {
  ShiftedZncc out;
  ShiftedPatchZnccBlock(target, source, x, y, n, 1, &shift, eps, derivative, &out);
  return out;
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_PATCH_STATISTICS_H_
