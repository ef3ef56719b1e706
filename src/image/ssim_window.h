#ifndef ZDEPTH_SRC_IMAGE_SSIM_WINDOW_H_
#define ZDEPTH_SRC_IMAGE_SSIM_WINDOW_H_

// SSIM of one 3x3 window and its loss, as Godard et al. (monodepth, CVPR 2017) use it
// in their appearance term: plain 3x3 means (average pooling, no Gaussian), second
// moments as E[v^2] - mu^2, and Wang et al.'s constants for a [0, 1] dynamic range:
//
//   SSIM = (2 mu_x mu_y + C1) (2 s_xy + C2) / ((mu_x^2 + mu_y^2 + C1) (s_xx + s_yy + C2))
//   l    = clip((1 - SSIM) / 2, 0, 1),       C1 = 0.01^2, C2 = 0.03^2
//
// x: the 9 target samples (constants), y: the 9 warped source samples, row-major over
// the window (k = 3 (j + 1) + (i + 1) for offsets i, j in -1..1). Written once for the
// SsimCost functor (templated, Jets) and the trainer's layer (SsimWithSlopes, double).
// The clip passes the derivative on its closed interval [0, 1], as TensorFlow's
// clip_by_value does (SSIM = 1 exactly, identical windows, gives l = 0 with slope -1/2).

#include "src/image/scalar.h"

namespace zdepth {

constexpr double kSsimC1 = 0.01 * 0.01;
constexpr double kSsimC2 = 0.03 * 0.03;
constexpr int kSsimRadius = 1;   // 3x3 window
constexpr int kSsimSamples = 9;  // samples per window

// The window's means and the four factors of SSIM = A1 A2 / (B1 B2).
template <typename T>
struct SsimFactors {
  double mu_x = 0.0;
  T mu_y, a1, a2, b1, b2;
};

template <typename T>
SsimFactors<T> ComputeSsimFactors(const double* x, const T* y) {
  const double inv_n = 1.0 / kSsimSamples;
  double mu_x = 0.0, e_xx = 0.0;
  T mu_y(0.0), e_yy(0.0), e_xy(0.0);
  for (int k = 0; k < kSsimSamples; ++k) {
    mu_x += x[k];
    e_xx += x[k] * x[k];
    mu_y += y[k];
    e_yy += y[k] * y[k];
    e_xy += x[k] * y[k];
  }
  mu_x *= inv_n;
  e_xx *= inv_n;
  mu_y = mu_y * inv_n;
  e_yy = e_yy * inv_n;
  e_xy = e_xy * inv_n;
  SsimFactors<T> f;
  f.mu_x = mu_x;
  f.mu_y = mu_y;
  f.a1 = 2.0 * mu_x * mu_y + kSsimC1;
  f.a2 = 2.0 * (e_xy - mu_x * mu_y) + kSsimC2;
  f.b1 = mu_x * mu_x + mu_y * mu_y + kSsimC1;
  f.b2 = (e_xx - mu_x * mu_x) + (e_yy - mu_y * mu_y) + kSsimC2;
  return f;
}

template <typename T>
T SsimIndex(const double* x, const T* y) {
  const SsimFactors<T> f = ComputeSsimFactors(x, y);
  return f.a1 * f.a2 / (f.b1 * f.b2);
}

template <typename T>
T SsimLoss(const T& ssim) {
  const T v = (1.0 - ssim) / 2.0;
  if (ScalarValue(v) < 0.0) return T(0.0);
  if (ScalarValue(v) > 1.0) return T(1.0);
  return v;
}

// The loss of one window and its derivative with respect to the warped samples in the
// form d l / d y_k = a + b y_k + c x_k (the same three numbers for all 9 samples).
struct SsimLossAndSlopes {
  double loss = 0.0;
  double a = 0.0, b = 0.0, c = 0.0;
};

// SSIM as a function of (mu_y, E[y^2], E[xy]) with mu_y = sum y_k / 9 etc.:
//   d SSIM / d E[y^2] = -SSIM / B2,   d SSIM / d E[xy] = 2 A1 / (B1 B2),
//   d SSIM / d mu_y   = 2 mu_x (A2 - A1) / (B1 B2) - 2 mu_y SSIM (1 / B1 - 1 / B2),
// A1 = 2 mu_x mu_y + C1, A2 = 2 s_xy + C2, B1 = mu_x^2 + mu_y^2 + C1, B2 = s_xx + s_yy + C2,
// so d SSIM / d y_k = (d/d mu_y + 2 y_k d/d E[y^2] + x_k d/d E[xy]) / 9.
inline SsimLossAndSlopes SsimWithSlopes(const double* x, const double* y) {
  const SsimFactors<double> f = ComputeSsimFactors(x, y);
  const double ssim = f.a1 * f.a2 / (f.b1 * f.b2);
  SsimLossAndSlopes out;
  out.loss = SsimLoss(ssim);
  const double v = (1.0 - ssim) / 2.0;
  if (v < 0.0 || v > 1.0) return out;  // clipped: no derivative
  const double d_mu_y =
      2.0 * f.mu_x * (f.a2 - f.a1) / (f.b1 * f.b2) - 2.0 * f.mu_y * ssim * (1.0 / f.b1 - 1.0 / f.b2);
  const double d_e_yy = -ssim / f.b2;
  const double d_e_xy = 2.0 * f.a1 / (f.b1 * f.b2);
  const double dl_dssim_over_n = -0.5 / kSsimSamples;
  out.a = dl_dssim_over_n * d_mu_y;
  out.b = dl_dssim_over_n * 2.0 * d_e_yy;
  out.c = dl_dssim_over_n * d_e_xy;
  return out;
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_SSIM_WINDOW_H_
