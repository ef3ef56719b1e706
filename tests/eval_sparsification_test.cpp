// Sparsification curves, AUSE / AURG and the D1 confidence AUC: hand-made examples and the
// properties that define them (src/eval/sparsification.h, d1_confidence_auc.h).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "src/common/uniform_values.h"
#include "src/eval/d1_confidence_auc.h"
#include "src/eval/sparsification.h"

namespace zdepth {
namespace {

constexpr int kAbsRel = static_cast<int>(SparsificationMetric::kAbsRel);
constexpr int kRmse = static_cast<int>(SparsificationMetric::kRmse);
constexpr int kA1 = static_cast<int>(SparsificationMetric::kA1);

// Five pixels, g = 1: p = 1.1, 1.5, 1.0, 2.0, 1.2.
//   |g-p|/g: .1 .5 0 1 .2      (g-p)^2: .01 .25 0 1 .04      ratio: 1.1 1.5 1 2 1.2
//   a1 outliers (ratio >= 1.25): pixels 1 and 3.
// Two steps (S = 2): step 0 keeps all, step 1 removes half: h = 1 * 4 / 2 = 2, the
// threshold is the 3rd smallest key, 3 pixels are kept. Areas: 0.25 c0 + 0.5 c1.
const std::vector<double> kGt = {1, 1, 1, 1, 1};
const std::vector<double> kPred = {1.1, 1.5, 1.0, 2.0, 1.2};

TEST(EvalSparsification, TwoStepsByHand) {
  // Confidence 5 4 1 2 3: step 1 keeps pixels 0, 1, 4. The oracles keep 0, 2, 4.
  const SparsificationResult r = EvaluateSparsification(kGt, kPred, {5, 4, 1, 2, 3}, 1, 2);
  const MetricSparsification& abs_rel = r.metric[kAbsRel];
  ASSERT_EQ(abs_rel.model.size(), 3u);
  EXPECT_DOUBLE_EQ(abs_rel.model[0], 1.8 / 5);
  EXPECT_DOUBLE_EQ(abs_rel.model[1], 0.8 / 3);
  EXPECT_DOUBLE_EQ(abs_rel.model[2], 0.0);
  EXPECT_DOUBLE_EQ(abs_rel.oracle[1], 0.3 / 3);
  // AUSE = 0.5 (0.8/3 - 0.1) = 1/12;  AURG = 0.36 - (0.25 * 0.36 + 0.5 * 0.8/3) = 0.27 - 0.4/3.
  EXPECT_NEAR(abs_rel.ause, 1.0 / 12, 1e-15);
  EXPECT_NEAR(abs_rel.aurg, 0.27 - 0.4 / 3, 1e-15);

  const MetricSparsification& rmse = r.metric[kRmse];
  EXPECT_DOUBLE_EQ(rmse.model[0], std::sqrt(1.3 / 5));
  EXPECT_DOUBLE_EQ(rmse.model[1], std::sqrt(0.30 / 3));
  EXPECT_DOUBLE_EQ(rmse.oracle[1], std::sqrt(0.05 / 3));
  EXPECT_NEAR(rmse.ause, 0.5 * (std::sqrt(0.1) - std::sqrt(0.05 / 3)), 1e-15);

  const MetricSparsification& a1 = r.metric[kA1];
  EXPECT_DOUBLE_EQ(a1.model[0], 0.4);        // 2 outliers of 5
  EXPECT_DOUBLE_EQ(a1.model[1], 1.0 / 3);    // pixel 1 among 0, 1, 4
  EXPECT_DOUBLE_EQ(a1.oracle[1], 0.0);       // both outliers removed
  EXPECT_NEAR(a1.ause, 0.5 / 3, 1e-15);
}

TEST(EvalSparsification, FractionalPercentileIndexKeepsTheKeysAboveTheInterpolatedValue) {
  // n = 6 distinct keys 0..5, S = 4: h = k * 5 / 4 = 0, 1.25, 2.5, 3.75, so the thresholds lie
  // strictly between keys for k >= 1 and 6, 4, 3, 2 pixels are kept. One a1 outlier, on the
  // most confident pixel, gives the curve 1/6, 1/4, 1/3, 1/2, then the closing 0.
  const std::vector<double> gt(6, 1.0);
  const std::vector<double> pred = {1, 1, 1, 1, 1, 2};
  const SparsificationCurves c = ComputeSparsificationCurves(gt, pred, {0, 1, 2, 3, 4, 5}, 4);
  const std::vector<double> expected = {1.0 / 6, 1.0 / 4, 1.0 / 3, 1.0 / 2, 0.0};
  ASSERT_EQ(c.values[kA1].size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_DOUBLE_EQ(c.values[kA1][k], expected[k]) << k;
}

TEST(EvalSparsification, TiedKeysAreKeptTogether) {
  // A constant confidence: every threshold equals the common key and every pixel is kept,
  // so the curve is flat at the full value and only the closing 0 differs. Poggi's AURG is
  // then c0 - area = c0 - (19 * 0.05 c0 + 0.025 c0) = c0 / 40.
  const std::vector<double> constant(kGt.size(), 0.7);
  const SparsificationResult r = EvaluateSparsification(kGt, kPred, constant, 3);
  const MetricSparsification& abs_rel = r.metric[kAbsRel];
  for (int k = 0; k < kSparsificationSteps; ++k) EXPECT_DOUBLE_EQ(abs_rel.model[k], 0.36) << k;
  EXPECT_DOUBLE_EQ(abs_rel.model[kSparsificationSteps], 0.0);
  EXPECT_NEAR(abs_rel.aurg, 0.36 / 40, 1e-15);
}

TEST(EvalSparsification, CurveAreaIsTheTrapezoidOverTheUnitInterval) {
  EXPECT_DOUBLE_EQ(CurveArea({1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(CurveArea({0, 1, 0}), 0.5);
  EXPECT_DOUBLE_EQ(CurveArea({2, 0, 0, 0, 0}), 0.25);
  EXPECT_THROW(CurveArea({1}), std::invalid_argument);
}

struct RandomImage {
  std::vector<double> gt, pred;
};

// n pixels, g uniform in [1, 80], p = g (1 + e) with e uniform in [-0.5, 0.5].
RandomImage MakeRandomImage(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  RandomImage image;
  image.gt = UniformValues(n, 1.0, 80.0, &rng);
  const std::vector<double> e = UniformValues(n, -0.5, 0.5, &rng);
  for (std::size_t i = 0; i < n; ++i) image.pred.push_back(image.gt[i] * (1.0 + e[i]));
  return image;
}

TEST(EvalSparsification, TheOracleOrderHasZeroAuseAndEveryOrderIsAtLeastTheOracle) {
  const RandomImage image = MakeRandomImage(2000, 7);
  for (int m = 0; m < kSparsificationMetricCount; ++m) {
    const auto metric = static_cast<SparsificationMetric>(m);
    std::vector<double> oracle_confidence;
    for (std::size_t i = 0; i < image.gt.size(); ++i)
      oracle_confidence.push_back(-OracleError(metric, image.gt[i], image.pred[i]));
    const SparsificationResult r = EvaluateSparsification(image.gt, image.pred, oracle_confidence, 11);
    EXPECT_EQ(r.metric[m].ause, 0.0) << SparsificationMetricName(metric);
    EXPECT_EQ(r.metric[m].model, r.metric[m].oracle);
    // The oracle removes the largest errors at every step: no order can beat it, so the
    // random order's curve lies on or above it at every step.
    for (int k = 0; k <= kSparsificationSteps; ++k) EXPECT_GE(r.metric[m].random[k], r.metric[m].oracle[k] - 1e-12);
    EXPECT_GT(r.metric[m].aurg_sampled, 0.0);  // the oracle beats the random order
  }
}

TEST(EvalSparsification, ARandomOrderGivesANearlyFlatCurve) {
  // abs_rel per pixel |e| is uniform in [0, 0.5]: mean 0.25, standard deviation
  // 0.5 / sqrt(12) = 0.1443. Keeping m of n pixels at random, the mean's standard deviation
  // is 0.1443 sqrt((n - m) / (m (n - 1))); at the last step (m = n / 20 = 1000 of 20000)
  // 0.00444. Every step stays within 5 of those of the full value, and the area differs
  // from that of the flat curve (closed by 0 like the others) by the same small amount.
  const std::size_t n = 20000;
  const RandomImage image = MakeRandomImage(n, 3);
  std::mt19937_64 rng(5);
  const std::vector<double> uninformative = UniformValues(n, 0.0, 1.0, &rng);
  const SparsificationResult r = EvaluateSparsification(image.gt, image.pred, uninformative, 99);
  for (const std::vector<double>* curve : {&r.metric[kAbsRel].random, &r.metric[kAbsRel].model}) {
    const double full = (*curve)[0];
    EXPECT_NEAR(full, 0.25, 5 * 0.1443 / std::sqrt(double(n)));
    for (int k = 1; k < kSparsificationSteps; ++k) {
      const double m = double(n) * (kSparsificationSteps - k) / kSparsificationSteps;
      const double sd = 0.1443 * std::sqrt((n - m) / (m * (n - 1)));
      EXPECT_NEAR((*curve)[k], full, 5 * sd) << "step " << k;
    }
  }
  // An uninformative confidence: AURG against the sampled random order near 0, Poggi's
  // AURG near c0 / 40 (the flat expectation has no closing 0).
  EXPECT_NEAR(r.metric[kAbsRel].aurg_sampled, 0.0, 0.005);
  EXPECT_NEAR(r.metric[kAbsRel].aurg, r.metric[kAbsRel].model[0] / 40, 0.005);
}

TEST(EvalSparsification, BadInput) {
  EXPECT_THROW(ComputeSparsificationCurves({}, {}, {}), std::invalid_argument);
  EXPECT_THROW(ComputeSparsificationCurves({1}, {1}, {1, 2}), std::invalid_argument);
  EXPECT_THROW(ComputeSparsificationCurves({1}, {1}, {std::nan("")}), std::invalid_argument);
  EXPECT_THROW(MeanSparsification({}), std::invalid_argument);
}

TEST(EvalD1Auc, OptimalAucClosedForm) {
  // eps + (1 - eps) ln(1 - eps): 0 at eps = 0, 1 at eps = 1;
  // eps = 0.3: ln 0.7 = -0.35667494, 0.3 + 0.7 ln 0.7 = 0.3 - 0.24967246 = 0.05032754.
  EXPECT_DOUBLE_EQ(OptimalD1Auc(0.0), 0.0);
  EXPECT_DOUBLE_EQ(OptimalD1Auc(1.0), 1.0);
  EXPECT_NEAR(OptimalD1Auc(0.3), 0.3 + 0.7 * std::log(0.7), 1e-15);
  EXPECT_NEAR(OptimalD1Auc(0.3), 0.05032754, 1e-8);
}

TEST(EvalD1Auc, FourPixelsByHand) {
  // One outlier of four (eps = 1/4); B(c) = outliers among the c most confident.
  // Least confident: B = 0 0 0 1, AUC = (1/4)(1/4) = 1/16.
  // Most confident:  B = 1 1 1 1, AUC = (1/4)(1 + 1/2 + 1/3 + 1/4) = 25/48.
  // Constant confidence: B(c) = c / 4, AUC = 1/4 = eps.
  const std::vector<std::uint8_t> outlier = {0, 1, 0, 0};
  const D1ConfidenceAuc best = ComputeD1ConfidenceAuc(outlier, {4, 1, 3, 2}, 4);
  EXPECT_DOUBLE_EQ(best.eps, 0.25);
  EXPECT_DOUBLE_EQ(best.auc, 1.0 / 16);
  EXPECT_DOUBLE_EQ(best.optimal_auc, 0.25 + 0.75 * std::log(0.75));
  EXPECT_EQ(best.roc, (std::vector<double>{0, 0, 0, 0.25}));
  EXPECT_DOUBLE_EQ(ComputeD1ConfidenceAuc(outlier, {1, 4, 3, 2}, 4).auc, 25.0 / 48);
  EXPECT_DOUBLE_EQ(ComputeD1ConfidenceAuc(outlier, {2, 2, 2, 2}, 4).auc, 0.25);
}

TEST(EvalD1Auc, TheOptimalOrderReachesTheClosedForm) {
  // n = 10000 pixels, 3000 outliers at random places, confidence = 1 - outlier (+ noise that
  // keeps the order): the optimal order. Its pixel sum lies in [closed form, closed form + eps/n].
  const std::size_t n = 10000;
  std::mt19937_64 rng(1);
  std::vector<std::uint8_t> outlier(n, 0);
  for (std::size_t i = 0; i < 3000; ++i) outlier[i] = 1;
  std::shuffle(outlier.begin(), outlier.end(), rng);
  const std::vector<double> noise = UniformValues(n, 0.0, 0.5, &rng);
  std::vector<double> confidence(n);
  for (std::size_t i = 0; i < n; ++i) confidence[i] = (outlier[i] ? 0.0 : 1.0) + noise[i];
  const D1ConfidenceAuc r = ComputeD1ConfidenceAuc(outlier, confidence, 20);
  EXPECT_DOUBLE_EQ(r.eps, 0.3);
  const double closed = 0.3 + 0.7 * std::log(0.7);
  EXPECT_GE(r.auc, closed);
  EXPECT_LE(r.auc, closed + 0.3 / n);
  // The opposite order is worst: B(c) = c up to 3000, then 3000, so
  // AUC = (3000 + 3000 sum_{c=3001..n} 1/c) / n -> eps + eps ln(1 / eps) = 0.3 + 0.3 ln(10/3) = 0.6612.
  // A random confidence is near eps (the AUC of a flat curve).
  std::vector<double> inverted(n), random = UniformValues(n, 0.0, 1.0, &rng);
  for (std::size_t i = 0; i < n; ++i) inverted[i] = -confidence[i];
  EXPECT_NEAR(ComputeD1ConfidenceAuc(outlier, inverted, 20).auc, 0.3 - 0.3 * std::log(0.3), 1e-3);
  EXPECT_NEAR(ComputeD1ConfidenceAuc(outlier, random, 20).auc, 0.3, 0.02);
}

TEST(EvalD1Auc, BadInput) {
  EXPECT_THROW(ComputeD1ConfidenceAuc({}, {}, 20), std::invalid_argument);
  EXPECT_THROW(ComputeD1ConfidenceAuc({1}, {1, 2}, 20), std::invalid_argument);
  EXPECT_THROW(ComputeD1ConfidenceAuc({1}, {std::nan("")}, 20), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
