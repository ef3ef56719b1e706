#ifndef ZDEPTH_SRC_COMMON_GRADIENT_COMPARISON_H_
#define ZDEPTH_SRC_COMMON_GRADIENT_COMPARISON_H_

// How every gradient check of the project compares two derivative arrays, and the row it
// reports (experiments/gradcheck prints one per check and the tests assert on it).
//
// relative error of entry k = |a_k - b_k| / max(|a_k|, |b_k|, floor)
// The absolute floor stops entries that are both ~0 from dividing noise by noise; each
// check states its floor next to its tolerance.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

namespace zdepth {

struct GradientCheckRow {
  std::string name;
  double max_abs_error = 0.0;
  double max_rel_error = 0.0;
  double tolerance = 0.0;  // on max_rel_error
  double floor = 0.0;      // absolute floor of the relative error's denominator
  std::size_t compared = 0;
  bool passed() const { return compared > 0 && std::isfinite(max_rel_error) && max_rel_error <= tolerance; }
};

// Folds entries into row (call repeatedly to compare several arrays under one name).
template <typename A, typename B>
void CompareGradients(const A* analytic, const B* reference, std::size_t count, GradientCheckRow* row) {
  for (std::size_t k = 0; k < count; ++k) {
    const double a = static_cast<double>(analytic[k]), b = static_cast<double>(reference[k]);
    const double abs_err = std::abs(a - b);
    const double rel_err = abs_err / std::max({std::abs(a), std::abs(b), row->floor});
    row->max_abs_error = std::max(row->max_abs_error, std::isnan(abs_err) ? INFINITY : abs_err);
    row->max_rel_error = std::max(row->max_rel_error, std::isnan(rel_err) ? INFINITY : rel_err);
  }
  row->compared += count;
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_COMMON_GRADIENT_COMPARISON_H_
