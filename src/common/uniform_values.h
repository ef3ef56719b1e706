#ifndef ZDEPTH_SRC_COMMON_UNIFORM_VALUES_H_
#define ZDEPTH_SRC_COMMON_UNIFORM_VALUES_H_

// Random inputs of the gradient checks and tests: n draws of U[lo, hi) from a seeded
// generator, so every check is repeatable for its seed.

#include <cstddef>
#include <random>
#include <vector>

namespace zdepth {

template <typename Rng>
std::vector<double> UniformValues(std::size_t n, double lo, double hi, Rng* rng) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = u(*rng);
  return v;
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_COMMON_UNIFORM_VALUES_H_
