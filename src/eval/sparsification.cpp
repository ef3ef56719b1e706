#include "src/eval/sparsification.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <random>
#include <stdexcept>

#include "src/common/uniform_values.h"

namespace zdepth {
namespace {

constexpr double kA1Threshold = 1.25;

// Index of the first kept pixel (in ascending key order) at step k: the first sorted key
// >= numpy's linear percentile at k / steps.
std::size_t FirstKept(const std::vector<double>& sorted_keys, int k, int steps) {
  const std::size_t n = sorted_keys.size();
  const unsigned long long scaled = static_cast<unsigned long long>(k) * (n - 1);
  const std::size_t lo = static_cast<std::size_t>(scaled / steps);
  const unsigned long long rem = scaled % steps;
  double threshold = sorted_keys[lo];
  if (rem != 0) {
    const double frac = static_cast<double>(rem) / steps;
    threshold = sorted_keys[lo] + frac * (sorted_keys[lo + 1] - sorted_keys[lo]);
  }
  return static_cast<std::size_t>(std::lower_bound(sorted_keys.begin(), sorted_keys.end(), threshold) -
                                  sorted_keys.begin());
}

}  // namespace

std::string SparsificationMetricName(SparsificationMetric metric) {
  switch (metric) {
    case SparsificationMetric::kAbsRel: return "abs_rel";
    case SparsificationMetric::kRmse: return "rmse";
    case SparsificationMetric::kA1: return "a1";
  }
  return "?";
}

double OracleError(SparsificationMetric metric, double gt, double pred) {
  switch (metric) {
    case SparsificationMetric::kAbsRel: return std::abs(gt - pred) / gt;
    case SparsificationMetric::kRmse: return (gt - pred) * (gt - pred);
    case SparsificationMetric::kA1: return std::max(gt / pred, pred / gt);
  }
  return 0.0;
}

SparsificationCurves ComputeSparsificationCurves(const std::vector<double>& gt, const std::vector<double>& pred,
                                                 const std::vector<double>& keys, int steps) {
  const std::size_t n = gt.size();
  if (pred.size() != n || keys.size() != n) {
    throw std::invalid_argument("ComputeSparsificationCurves: " + std::to_string(n) + " GT values, " +
                                std::to_string(pred.size()) + " predictions and " + std::to_string(keys.size()) +
                                " keys must match");
  }
  if (n == 0) throw std::invalid_argument("ComputeSparsificationCurves: no pixel (empty mask)");
  if (steps < 1) throw std::invalid_argument("ComputeSparsificationCurves: steps must be >= 1");
  for (double k : keys) {
    if (std::isnan(k)) throw std::invalid_argument("ComputeSparsificationCurves: a key is NaN");
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<double> sorted_keys(n);
  for (std::size_t i = 0; i < n; ++i) sorted_keys[i] = keys[order[i]];

  // Suffix sums over the ascending order: kept pixels are always a suffix.
  std::vector<double> abs_rel(n + 1, 0.0), sq(n + 1, 0.0), outliers(n + 1, 0.0);
  for (std::size_t i = n; i-- > 0;) {
    const double g = gt[order[i]], p = pred[order[i]];
    abs_rel[i] = abs_rel[i + 1] + OracleError(SparsificationMetric::kAbsRel, g, p);
    sq[i] = sq[i + 1] + OracleError(SparsificationMetric::kRmse, g, p);
    outliers[i] = outliers[i + 1] + (OracleError(SparsificationMetric::kA1, g, p) >= kA1Threshold ? 1.0 : 0.0);
  }
  SparsificationCurves curves;
  for (auto& v : curves.values) v.assign(steps + 1, 0.0);
  for (int k = 0; k < steps; ++k) {
    const std::size_t first = FirstKept(sorted_keys, k, steps);
    const double kept = static_cast<double>(n - first);  // >= 1: the largest key is always kept
    curves.values[0][k] = abs_rel[first] / kept;
    curves.values[1][k] = std::sqrt(sq[first] / kept);
    curves.values[2][k] = outliers[first] / kept;
  }
  return curves;
}

double CurveArea(const std::vector<double>& curve) {
  if (curve.size() < 2) throw std::invalid_argument("CurveArea: need at least 2 samples");
  const double dx = 1.0 / static_cast<double>(curve.size() - 1);
  double area = 0.0;
  for (std::size_t i = 0; i + 1 < curve.size(); ++i) area += 0.5 * (curve[i] + curve[i + 1]) * dx;
  return area;
}

SparsificationResult EvaluateSparsification(const std::vector<double>& gt, const std::vector<double>& pred,
                                            const std::vector<double>& confidence, unsigned long long seed,
                                            int steps) {
  const SparsificationCurves model = ComputeSparsificationCurves(gt, pred, confidence, steps);
  std::mt19937_64 rng(seed);
  const SparsificationCurves random =
      ComputeSparsificationCurves(gt, pred, UniformValues(gt.size(), 0.0, 1.0, &rng), steps);
  SparsificationResult result;
  std::vector<double> oracle_keys(gt.size());
  for (int m = 0; m < kSparsificationMetricCount; ++m) {
    const auto metric = static_cast<SparsificationMetric>(m);
    for (std::size_t i = 0; i < gt.size(); ++i) oracle_keys[i] = -OracleError(metric, gt[i], pred[i]);
    MetricSparsification& r = result.metric[m];
    r.model = model.values[m];
    r.random = random.values[m];
    r.oracle = ComputeSparsificationCurves(gt, pred, oracle_keys, steps).values[m];
    const double model_area = CurveArea(r.model);
    r.ause = model_area - CurveArea(r.oracle);
    r.aurg = r.model[0] - model_area;
    r.aurg_sampled = CurveArea(r.random) - model_area;
  }
  return result;
}

SparsificationResult MeanSparsification(const std::vector<SparsificationResult>& per_image) {
  if (per_image.empty()) throw std::invalid_argument("MeanSparsification: no image");
  SparsificationResult mean = per_image.front();
  for (std::size_t i = 1; i < per_image.size(); ++i) {
    for (int m = 0; m < kSparsificationMetricCount; ++m) {
      MetricSparsification& acc = mean.metric[m];
      const MetricSparsification& add = per_image[i].metric[m];
      if (add.model.size() != acc.model.size()) throw std::invalid_argument("MeanSparsification: step counts differ");
      for (std::size_t k = 0; k < acc.model.size(); ++k) {
        acc.model[k] += add.model[k];
        acc.oracle[k] += add.oracle[k];
        acc.random[k] += add.random[k];
      }
      acc.ause += add.ause;
      acc.aurg += add.aurg;
      acc.aurg_sampled += add.aurg_sampled;
    }
  }
  const double n = static_cast<double>(per_image.size());
  for (MetricSparsification& acc : mean.metric) {
    for (auto* curve : {&acc.model, &acc.oracle, &acc.random})
      for (double& v : *curve) v /= n;
    acc.ause /= n;
    acc.aurg /= n;
    acc.aurg_sampled /= n;
  }
  return mean;
}

}  // namespace zdepth
