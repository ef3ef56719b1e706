// Values of the per-scale loss layers (src/losses/) against figures derived by hand or
// from how synthetic pairs were made: a pair with a known constant disparity, linear
// left/right fields that are consistent by construction, and tiny hand-computed cases.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "src/image/patch_statistics.h"
#include "src/losses/confidence_loss.h"
#include "src/losses/disparity_smoothness_loss.h"
#include "src/losses/lr_consistency_loss.h"
#include "src/losses/patch_matching_loss.h"
#include "src/losses/view_reconstruction_loss.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

constexpr int kW = 64, kH = 32, kTrue = 4;  // right(x) = left(x + 4): d_l = d_r = 4

class ShiftedPair : public ::testing::Test {
 protected:
  void SetUp() override {
    left_ = testing::TexturedImage(kW, kH, 3, 21);
    right_ = testing::ShiftLeftByDisparity(left_, kTrue);
    left_grey_ = ToGrey(left_);
    right_grey_ = ToGrey(right_);
  }
  std::vector<double> Constant(double d) const { return std::vector<double>(kW * kH, d); }
  double Vr(View view, double d) const {
    const std::vector<double> disparity = Constant(d);
    return view == View::kLeft
               ? ViewReconstructionForward(left_, right_, view, disparity.data(), 1.0, static_cast<double*>(nullptr), nullptr)
               : ViewReconstructionForward(right_, left_, view, disparity.data(), 1.0, static_cast<double*>(nullptr), nullptr);
  }
  double Pm(View view, double d, int n) const {
    const std::vector<double> disparity = Constant(d);
    return view == View::kLeft
               ? PatchMatchingForward(left_grey_, right_grey_, view, n, kZnccEpsilon, disparity.data(), 1.0,
                                      static_cast<double*>(nullptr), nullptr)
               : PatchMatchingForward(right_grey_, left_grey_, view, n, kZnccEpsilon, disparity.data(), 1.0,
                                      static_cast<double*>(nullptr), nullptr);
  }
  Image left_, right_, left_grey_, right_grey_;
};

// The right view is an exact copy of the left shifted by 4, edge repeated as the sampler
// clamps: reconstructing it at d_r = 4 is exact at every pixel.
TEST_F(ShiftedPair, RightViewReconstructionIsExactAtTheTruth) { EXPECT_EQ(Vr(View::kRight, kTrue), 0.0); }

// The left view is exact where x - 4 >= 0; left of that the sampler reads right(0) =
// left(4), so the mean is the colour difference of the first 4 columns to column 4.
TEST_F(ShiftedPair, LeftViewReconstructionAtTheTruthIsTheBorderError) {
  double expected = 0.0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kTrue; ++x)
      for (int c = 0; c < 3; ++c)
        expected += std::abs(static_cast<double>(left_.at(c, y, x)) - left_.at(c, y, kTrue)) / 3.0;
  expected /= kW * kH;
  EXPECT_NEAR(Vr(View::kLeft, kTrue), expected, 1e-12);
}

TEST_F(ShiftedPair, ReconstructionAndPatchMatchingAreMinimalAtTheTruth) {
  for (View view : {View::kLeft, View::kRight}) {
    double best_vr = 1e9, best_vr_d = -1, best_pm = 1e9, best_pm_d = -1;
    for (double d = 0.0; d <= 8.0; d += 0.25) {
      const double vr = Vr(view, d), pm = Pm(view, d, 5);
      if (vr < best_vr) best_vr = vr, best_vr_d = d;
      if (pm < best_pm) best_pm = pm, best_pm_d = d;
    }
    EXPECT_EQ(best_vr_d, kTrue);
    EXPECT_EQ(best_pm_d, kTrue);
  }
  // Interior patches match exactly (C -> 1 up to eps); the mean is dominated by the
  // few border columns whose samples are clamped.
  EXPECT_LT(Pm(View::kRight, kTrue, 5), 0.02);
  for (int n : {5, 7, 9}) EXPECT_LT(Pm(View::kLeft, kTrue, n), Pm(View::kLeft, kTrue + 1, n)) << n;
}

TEST_F(ShiftedPair, SmoothnessAndConsistencyVanishForEqualConstantFields) {
  const std::vector<double> d = Constant(3.7);
  const EdgeWeightMaps weights = ComputeEdgeWeightMaps(left_);
  EXPECT_EQ(DisparitySmoothnessForward(weights, d.data(), 1.0, static_cast<double*>(nullptr)), 0.0);
  for (View view : {View::kLeft, View::kRight}) {
    EXPECT_EQ(LrConsistencyForward(view, kW, kH, d.data(), d.data(), 1.0, static_cast<double*>(nullptr), nullptr), 0.0);
  }
}

// d_l(x) = x / 10 puts left pixel x at u = 0.9 x in the right view, so d_r(u) = u / 9 is
// consistent with it. Linear interpolation of a linear field is exact: the left view's
// loss is 0 everywhere (u stays inside the row). The right view maps x to 10 x / 9,
// which leaves the row beyond x = 0.9 (W - 1); there d_l is read at W - 1 (clamped) and
// the loss is x / 9 - (W - 1) / 10.
TEST(LrConsistency, LinearConsistentFieldsCostZeroWhereTheyStayInside) {
  std::vector<double> d_l(kW * kH), d_r(kW * kH), loss(kW * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      d_l[y * kW + x] = x / 10.0;
      d_r[y * kW + x] = x / 9.0;
    }
  EXPECT_NEAR(LrConsistencyForward(View::kLeft, kW, kH, d_l.data(), d_r.data(), 1.0, loss.data(), nullptr), 0.0, 1e-14);
  for (double l : loss) EXPECT_NEAR(l, 0.0, 1e-13);
  double expected_mean = 0.0;
  LrConsistencyForward(View::kRight, kW, kH, d_r.data(), d_l.data(), 1.0, loss.data(), nullptr);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double expected = std::max(0.0, x / 9.0 - (kW - 1) / 10.0);
      EXPECT_NEAR(loss[y * kW + x], expected, 1e-12) << x;
      expected_mean += expected / (kW * kH);
    }
  EXPECT_GT(expected_mean, 0.0);
}

// A 4 x 2 grey image [0 0 1 1; 0 0 1 1]: x weights 1, 1/e, 1; y weights 1.
// Disparity [0 1 3 3; 1 1 1 1]: x terms 1 + 2/e + 0, y terms 1 + 0 + 2 + 2; L = (6 + 2/e) / 8,
// every pixel in the mean. Gradient x 8 (sign(0) = 0 for the equal pair (2,0)-(3,0)):
// [-2, 1 - 1/e, 1 + 1/e, 1; 1, 0, -1, -1].
TEST(DisparitySmoothness, HandComputedFourByTwo) {
  Image image(4, 2, 1);
  for (int y = 0; y < 2; ++y) image.at(0, y, 2) = image.at(0, y, 3) = 1.0f;
  const std::vector<double> d = {0, 1, 3, 3, 1, 1, 1, 1};
  const double e = std::exp(-1.0);
  const EdgeWeightMaps weights = ComputeEdgeWeightMaps(image);
  std::vector<double> loss(8);
  EXPECT_NEAR(DisparitySmoothnessForward(weights, d.data(), 1.0, loss.data()),
              (6.0 + 2.0 * e) / 8.0, 1e-15);
  EXPECT_NEAR(loss[0], 1.0 + 1.0, 1e-15);  // x: |1 - 0| * 1, y: |1 - 0| * 1
  EXPECT_NEAR(loss[1], 2.0 * e, 1e-15);    // x: |3 - 1| / e, y: 0
  EXPECT_NEAR(loss[3], 2.0, 1e-15);        // last column: y only
  EXPECT_NEAR(loss[4], 0.0, 1e-15);        // last row: x only, equal neighbours
  std::vector<double> grad(8, 0.0);
  DisparitySmoothnessBackward(weights, d.data(), 1.0, 8.0, grad.data());
  const std::vector<double> expected = {-2, 1 - e, 1 + e, 1, 1, 0, -1, -1};
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(grad[k], expected[k], 1e-15) << k;
  // Width fractions: d = 0.25 * value; the loss scales by 4 and so does the gradient.
  std::vector<double> fractions(8), grad_f(8, 0.0);
  for (int k = 0; k < 8; ++k) fractions[k] = d[k] / 4.0;
  EXPECT_NEAR(DisparitySmoothnessForward(weights, fractions.data(), 4.0, static_cast<double*>(nullptr)),
              (6.0 + 2.0 * e) / 8.0, 1e-15);
  DisparitySmoothnessBackward(weights, fractions.data(), 4.0, 8.0, grad_f.data());
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(grad_f[k], 4.0 * expected[k], 1e-14) << k;
}

// One row, one channel: target [0.2 0.4 0.6 0.8], source [0.1 0.5 0.3 0.9], left view
// (source at x - d), d = [0.5 0.5 1.25 5]: samples at -0.5 (clamped: 0.1), 0.5 (0.3),
// 0.75 (0.4), -2 (clamped: 0.1); errors 0.1, 0.1, 0.2, 0.7, mean 0.275. d l / d d =
// -sign(err) * slope * (-1): 0 (clamped), 0.4, 0.4, 0 (clamped); the mean's gradient / 4.
TEST(ViewReconstruction, HandComputedRow) {
  Image target(4, 1, 1), source(4, 1, 1);
  const float t[] = {0.2f, 0.4f, 0.6f, 0.8f}, s[] = {0.1f, 0.5f, 0.3f, 0.9f};
  for (int x = 0; x < 4; ++x) target.at(0, 0, x) = t[x], source.at(0, 0, x) = s[x];
  const std::vector<double> d = {0.5, 0.5, 1.25, 5.0};
  ViewReconstructionCache cache;
  EXPECT_NEAR(ViewReconstructionForward(target, source, View::kLeft, d.data(), 1.0, static_cast<double*>(nullptr), &cache),
              0.275, 1e-7);
  std::vector<double> grad(4, 0.0);
  ViewReconstructionBackward(cache, 1.0, grad.data());
  const double expected[] = {0.0, 0.1, 0.1, 0.0};
  for (int x = 0; x < 4; ++x) EXPECT_NEAR(grad[x], expected[x], 1e-7) << x;
}

// One row [1 2 3] against [1 3 2], 3 x 3 patches at d = 0 (the rows above and below
// repeat the row, so the statistics are those of 3 samples). x = 1: C = 1/2 (zncc_test's
// hand case), L_PM = 1/4. x = 0: [1 1 2] vs [1 1 3], perfectly correlated, L_PM = 0.
// x = 2: [2 3 3] vs [3 2 2], anti-correlated, L_PM = 1. eps -> 0 (1e-14).
TEST(PatchMatching, HandComputedRow) {
  Image a(3, 1, 1), b(3, 1, 1);
  const float va[] = {1, 2, 3}, vb[] = {1, 3, 2};
  for (int x = 0; x < 3; ++x) a.at(0, 0, x) = va[x], b.at(0, 0, x) = vb[x];
  const std::vector<double> d(3, 0.0);
  std::vector<double> loss(3);
  for (View view : {View::kLeft, View::kRight}) {  // ZNCC is symmetric; at d = 0 both views agree
    const double mean = PatchMatchingForward(a, b, view, 3, 1e-14, d.data(), 1.0, loss.data(), nullptr);
    EXPECT_NEAR(loss[0], 0.0, 1e-12);
    EXPECT_NEAR(loss[1], 0.25, 1e-12);
    EXPECT_NEAR(loss[2], 1.0, 1e-12);
    EXPECT_NEAR(mean, 1.25 / 3.0, 1e-12);
  }
}

// target_lpm [0.2 0.5 0.9], P [0.7 0.1 0.3]: P - (1 - L) = -0.1, -0.4, 0.2; mean 0.7 / 3;
// d / dP = sign / 3, times the caller's scale; the target receives nothing.
TEST(Confidence, HandComputed) {
  const double lpm[] = {0.2, 0.5, 0.9}, p[] = {0.7, 0.1, 0.3};
  double grad[] = {1.0, 1.0, 1.0};  // accumulated into
  EXPECT_NEAR(ConfidenceLoss(lpm, p, 3, grad, 0.5), 0.7 / 3.0, 1e-15);
  EXPECT_NEAR(grad[0], 1.0 - 0.5 / 3.0, 1e-15);
  EXPECT_NEAR(grad[1], 1.0 - 0.5 / 3.0, 1e-15);
  EXPECT_NEAR(grad[2], 1.0 + 0.5 / 3.0, 1e-15);
  const float lpm_f[] = {0.0f, 1.0f}, p_f[] = {1.0f, 0.0f};  // perfect: confidence 1 - L_PM
  EXPECT_EQ(ConfidenceLoss(lpm_f, p_f, 2, static_cast<float*>(nullptr), 1.0), 0.0);
}

}  // namespace
}  // namespace zdepth
