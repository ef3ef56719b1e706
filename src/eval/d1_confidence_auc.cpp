#include "src/eval/d1_confidence_auc.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <string>

namespace zdepth {

double OptimalD1Auc(double eps) {
  if (eps >= 1.0) return 1.0;  // the limit of (1 - eps) ln(1 - eps) is 0
  return eps + (1.0 - eps) * std::log1p(-eps);
}

D1ConfidenceAuc ComputeD1ConfidenceAuc(const std::vector<std::uint8_t>& outlier,
                                       const std::vector<double>& confidence, int steps) {
  const std::size_t n = outlier.size();
  if (confidence.size() != n) {
    throw std::invalid_argument("ComputeD1ConfidenceAuc: " + std::to_string(n) + " pixels but " +
                                std::to_string(confidence.size()) + " confidences");
  }
  if (n == 0) throw std::invalid_argument("ComputeD1ConfidenceAuc: no pixel (empty mask)");
  if (steps < 1) throw std::invalid_argument("ComputeD1ConfidenceAuc: steps must be >= 1");
  for (double c : confidence) {
    if (std::isnan(c)) throw std::invalid_argument("ComputeD1ConfidenceAuc: a confidence is NaN");
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return confidence[a] > confidence[b]; });

  // cumulative[c] = B(c), tie groups filled linearly.
  std::vector<double> cumulative(n + 1, 0.0);
  std::size_t start = 0;
  while (start < n) {
    std::size_t end = start + 1;
    while (end < n && confidence[order[end]] == confidence[order[start]]) ++end;
    double group_bad = 0.0;
    for (std::size_t i = start; i < end; ++i) group_bad += outlier[order[i]] ? 1.0 : 0.0;
    const double rate = group_bad / static_cast<double>(end - start);
    for (std::size_t c = start + 1; c <= end; ++c) cumulative[c] = cumulative[start] + rate * static_cast<double>(c - start);
    cumulative[end] = cumulative[start] + group_bad;  // exact at the group's end
    start = end;
  }
  D1ConfidenceAuc result;
  result.eps = cumulative[n] / static_cast<double>(n);
  double sum = 0.0;
  for (std::size_t c = 1; c <= n; ++c) sum += cumulative[c] / static_cast<double>(c);
  result.auc = sum / static_cast<double>(n);
  result.optimal_auc = OptimalD1Auc(result.eps);
  for (int k = 1; k <= steps; ++k) {
    const std::size_t c = std::max<std::size_t>(1, (static_cast<unsigned long long>(k) * n + steps - 1) / steps);
    result.roc.push_back(cumulative[c] / static_cast<double>(c));
    const double p = static_cast<double>(k) / steps;
    result.optimal_roc.push_back(std::max(0.0, (p - (1.0 - result.eps)) / p));
  }
  return result;
}

}  // namespace zdepth
