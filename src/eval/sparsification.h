#ifndef ZDEPTH_SRC_EVAL_SPARSIFICATION_H_
#define ZDEPTH_SRC_EVAL_SPARSIFICATION_H_

// Sparsification curves, AUSE and AURG of a confidence map, after Poggi et al., "On the
// uncertainty of self-supervised monocular depth estimation", CVPR 2020, behaving as their
// published evaluate.py (compute_aucs) does, with 20 steps of 5 % instead of its default 50.
//
// Over the n evaluated pixels of one image (GT g > 0, clipped prediction p > 0) and one
// ordering key per pixel (higher = kept longer):
//   step k = 0 .. S-1 (S = 20) removes the fraction k / S: it keeps the pixels whose key is
//     >= numpy's linear percentile of the keys at k / S, i.e. with the keys sorted
//     v_0 <= .. <= v_{n-1} and h = k (n - 1) / S (computed exactly in integers),
//     t_k = v_floor(h) + (h - floor(h)) (v_floor(h)+1 - v_floor(h)). Ties at t_k are all kept.
//   curve value c_k = the metric over the kept pixels:
//     abs_rel = mean |g - p| / g,  rmse = sqrt(mean (g - p)^2),
//     a1 = #{max(g/p, p/g) >= 1.25} / kept   (Poggi's inversion: the outlier rate 1 - a1,
//                                             so that every curve is lower-is-better);
//   c_S = 0 closes the curve at x = 1 (Poggi's "add 0 for final sampling").
// Orders: the model keeps its most confident pixels (key = confidence); the oracle of a
// metric removes its largest per-pixel errors first (key = -|g - p| / g, -(g - p)^2 or
// -max(g/p, p/g)); random uses seeded uniform keys.
// Areas are trapezoids over x_k = k / S in [0, 1]:
//   AUSE = area(model) - area(oracle)                          (>= 0; 0 for the oracle itself)
//   AURG = c_0 - area(model)                                   (Poggi's: the random curve's
//          expectation is the flat full-image value c_0 over [0, 1], without the closing 0,
//          so a confidence carrying no information scores c_0 / (2 S), not 0)
//   aurg_sampled = area(random) - area(model)                  (the sampled random order,
//          closed by 0 like the others: near 0 for an uninformative confidence)
// A data set's figures are the means over images.

#include <cstdint>
#include <string>
#include <vector>

namespace zdepth {

constexpr int kSparsificationSteps = 20;

enum class SparsificationMetric { kAbsRel = 0, kRmse = 1, kA1 = 2 };
constexpr int kSparsificationMetricCount = 3;

// "abs_rel", "rmse", "a1".
std::string SparsificationMetricName(SparsificationMetric metric);

// The per-pixel error whose order is the metric's oracle.
double OracleError(SparsificationMetric metric, double gt, double pred);

// The S + 1 curve values (see above) of each metric for one ordering.
struct SparsificationCurves {
  std::vector<double> values[kSparsificationMetricCount];  // each S + 1 long, last = 0
};

// gt, pred, keys: same length n >= 1. Throws std::invalid_argument otherwise, or if a key
// is NaN or steps < 1.
SparsificationCurves ComputeSparsificationCurves(const std::vector<double>& gt, const std::vector<double>& pred,
                                                 const std::vector<double>& keys, int steps = kSparsificationSteps);

// Trapezoid area of equally spaced samples over [0, 1] (curve.size() >= 2).
double CurveArea(const std::vector<double>& curve);

struct MetricSparsification {
  std::vector<double> model, oracle, random;  // S + 1 values each
  double ause = 0.0;
  double aurg = 0.0;
  double aurg_sampled = 0.0;
};

struct SparsificationResult {
  MetricSparsification metric[kSparsificationMetricCount];
};

// All three orders for every metric on one image's evaluated pixels. seed: the random
// order's generator (std::mt19937_64).
SparsificationResult EvaluateSparsification(const std::vector<double>& gt, const std::vector<double>& pred,
                                            const std::vector<double>& confidence, unsigned long long seed,
                                            int steps = kSparsificationSteps);

// Mean over images of every curve value and figure; throws std::invalid_argument if empty
// or the images' step counts differ.
SparsificationResult MeanSparsification(const std::vector<SparsificationResult>& per_image);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_SPARSIFICATION_H_
