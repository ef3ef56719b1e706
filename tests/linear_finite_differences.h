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
  // One random entry of values (w when of_w, else x) against its analytic derivative.
  auto probe = [&](const std::vector<float>& values, const std::vector<float>& analytic, bool of_w) {
    const std::size_t j = std::uniform_int_distribution<std::size_t>(0, values.size() - 1)(*rng);
    auto plus = values, minus = values;
    plus[j] += h;
    minus[j] -= h;
    const double fd = of_w ? (loss(x, plus) - loss(x, minus)) / (2.0 * h) : (loss(plus, w) - loss(minus, w)) / (2.0 * h);
    err = std::max(err, std::abs(analytic_factor * analytic[j] - fd));
    scale = std::max(scale, std::abs(fd));
  };
  for (int i = 0; i < 12; ++i) {
    probe(w, dw, true);
    probe(x, dx, false);
  }
  return err / scale;
}

}  // namespace zdepth::nn

#endif  // ZDEPTH_TESTS_LINEAR_FINITE_DIFFERENCES_H_
