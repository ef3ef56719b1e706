#ifndef ZDEPTH_TESTS_LINEAR_FINITE_DIFFERENCES_H_
#define ZDEPTH_TESTS_LINEAR_FINITE_DIFFERENCES_H_

// Central differences of a float pass that is linear in its weights and its input (a
// convolution read out by L = sum(r * out) with identity activation): the differences are
// exact up to float rounding for any step, so an analytic gradient off by 0.1 % stands out.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace zdepth::nn {

// loss(x, w) evaluates L. Over 12 random entries of w and 12 of x: the largest
// |analytic_factor * analytic - difference| / max |difference|, for the analytic dL/dw (dw)
// and dL/dx (dx) of L at (x, w).
template <typename Loss>
double LinearFiniteDifferenceError(Loss&& loss, const std::vector<float>& x, const std::vector<float>& w,
                                   const std::vector<float>& dx, const std::vector<float>& dw, double analytic_factor,
                                   std::mt19937* rng) {
  const float h = 0.25f;  // exact in float; L is linear, so any step gives the derivative
  double err = 0.0, scale = 1e-30;
  std::uniform_int_distribution<std::size_t> pick_w(0, w.size() - 1), pick_x(0, x.size() - 1);
  for (int probe = 0; probe < 12; ++probe) {
    const std::size_t j = pick_w(*rng);
    auto wp = w, wm = w;
    wp[j] += h;
    wm[j] -= h;
    const double fd = (loss(x, wp) - loss(x, wm)) / (2.0 * h);
    err = std::max(err, std::abs(analytic_factor * dw[j] - fd));
    scale = std::max(scale, std::abs(fd));
    const std::size_t i = pick_x(*rng);
    auto xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const double fdi = (loss(xp, w) - loss(xm, w)) / (2.0 * h);
    err = std::max(err, std::abs(analytic_factor * dx[i] - fdi));
    scale = std::max(scale, std::abs(fdi));
  }
  return err / scale;
}

}  // namespace zdepth::nn

#endif  // ZDEPTH_TESTS_LINEAR_FINITE_DIFFERENCES_H_
