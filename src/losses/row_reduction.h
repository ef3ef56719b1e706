#ifndef ZDEPTH_SRC_LOSSES_ROW_REDUCTION_H_
#define ZDEPTH_SRC_LOSSES_ROW_REDUCTION_H_

// The sum over pixels every loss layer needs for its mean, parallel over rows with
// OpenMP and deterministic: each row's partial sum is computed by one thread, then the
// partials are added in row order, so the result does not depend on the thread count
// (an OpenMP reduction's combining order does).

#include <cstddef>
#include <vector>

namespace zdepth {

// row_sum(y) -> double for y in [0, rows); partials is reused storage (resized once).
template <typename RowSum>
double ParallelRowSum(int rows, std::vector<double>* partials, const RowSum& row_sum) {
  partials->resize(static_cast<std::size_t>(rows));
  double* out = partials->data();
#pragma omp parallel for schedule(static)
  for (int y = 0; y < rows; ++y) out[y] = row_sum(y);
  double total = 0.0;
  for (int y = 0; y < rows; ++y) total += out[y];
  return total;
}

// Partial-sum storage for a forward-only call (no cache to keep it in), reused per thread.
inline std::vector<double>* ScratchRowSums() {
  thread_local std::vector<double> sums;
  return &sums;
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_ROW_REDUCTION_H_
