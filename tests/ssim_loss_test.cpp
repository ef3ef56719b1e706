// The SSIM appearance layer (src/losses/ssim_loss.h) and the ssim_l1 total of the one
// definition (src/losses/paper_loss.h): values derived by hand (identical views, flat
// images with constant offsets, one 3x3 window), the warp direction of both views, the
// float path against the double path, the fused loss against the layer, the weights
// ssim_l1 ignores, thread-count independence and clear errors.

#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "cost_functions/ssim_cost.h"
#include "src/losses/ssim_loss.h"
#include "src/losses/stereo_loss.h"
#include "src/losses/stereo_pyramid.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

constexpr double kC1 = 1e-4, kC2 = 9e-4;  // 0.01^2, 0.03^2 (Wang et al., monodepth)

// The loss of a window whose target and warped samples are both flat, a and b:
// s_xx = s_yy = s_xy = 0, so SSIM = (2ab + C1) C2 / ((a^2 + b^2 + C1) C2).
double FlatWindowLoss(double a, double b) { return (1.0 - (2 * a * b + kC1) / (a * a + b * b + kC1)) / 2.0; }

Image Flat(int w, int h, const std::vector<float>& channel_values) {
  Image image(w, h, static_cast<int>(channel_values.size()));
  for (int c = 0; c < image.channels; ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) image.at(c, y, x) = channel_values[c];
  return image;
}

std::vector<double> RandomDisparity(std::size_t n, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> d(n);
  for (double& v : d) v = static_cast<float>(u(rng));  // float-representable: both paths see one value
  return d;
}

// Disparity 0 at every scale and view, forward only.
struct ZeroDisparities {
  explicit ZeroDisparities(const StereoPyramid& pyramid) {
    for (int s = 0; s < kPyramidLevels; ++s) value[s].assign(2 * pyramid.left[s].plane_size(), 0.0);
  }
  std::array<const double*, kPyramidLevels> values() const {
    return {value[0].data(), value[1].data(), value[2].data(), value[3].data()};
  }
  std::array<std::vector<double>, kPyramidLevels> value;
};

TEST(SsimLoss, IdenticalViewsAtZeroDisparityHaveLossAndGradientZero) {
  const Image image = testing::TexturedImage(24, 12, 3, 4);
  const std::vector<double> d(24 * 12, 0.0);
  for (View view : {View::kLeft, View::kRight}) {
    SsimCache cache;
    std::vector<double> loss_map(d.size(), -1.0), grad(d.size(), 0.0);
    EXPECT_NEAR(SsimForward(image, image, view, d.data(), 1.0, loss_map.data(), &cache), 0.0, 1e-14);
    SsimBackward(cache, 1.0, grad.data());
    for (double v : loss_map) EXPECT_NEAR(v, 0.0, 1e-14);  // SSIM = 1 inside, 0 on the border
    // SSIM = 1 is its maximum: the derivative vanishes.
    for (double g : grad) EXPECT_NEAR(g, 0.0, 1e-12);
  }
}

TEST(SsimLoss, FlatImagesWithConstantOffsetsGiveTheClosedForm) {
  // Dyadic values, so the pyramid's area averages keep them exact.
  const std::vector<float> a = {0.5f, 0.75f, 0.375f}, b = {0.25f, 0.125f, 0.375f};
  const Image target = Flat(32, 24, a), source = Flat(32, 24, b);  // 1/8 scale: 4x3
  double expected = 0.0, expected_l1 = 0.0;
  for (int c = 0; c < 3; ++c) {
    expected += FlatWindowLoss(a[c], b[c]) / 3.0;
    expected_l1 += std::abs(a[c] - b[c]) / 3.0;
  }
  // Any disparity: a flat source warps to itself, with slope 0.
  const std::vector<double> d = RandomDisparity(32 * 24, -5.0, 9.0, 1);
  SsimCache cache;
  std::vector<double> grad(d.size(), 0.0);
  EXPECT_NEAR(SsimForward(target, source, View::kLeft, d.data(), 1.0, static_cast<double*>(nullptr), &cache),
              expected, 1e-14);
  SsimBackward(cache, 1.0, grad.data());
  for (double g : grad) EXPECT_EQ(g, 0.0);

  // The fused loss under ssim_l1 at d = 0 on a flat pair: L_SSIM and L_VR as above at
  // every scale and view (the right view sees the offsets mirrored, |.| and SSIM are
  // symmetric), L_DS = L_DC = 0, so total = 0.85 L_SSIM + 0.15 L1.
  const StereoPyramid pyramid = BuildStereoPyramid(target, source);
  const ZeroDisparities zero(pyramid);
  StereoLossOptions options;
  options.appearance = AppearanceLoss::kSsimL1;
  const LossTerms terms = StereoLossForwardBackward<double>(pyramid, zero.values(), {}, 1.0, options);
  EXPECT_NEAR(terms.ssim, expected, 1e-14);
  EXPECT_NEAR(terms.vr, expected_l1, 1e-14);
  EXPECT_NEAR(terms.total, 0.85 * expected + 0.15 * expected_l1, 1e-14);
}

// One 3x3 window by hand. Target x: a middle row of ones, so mu_x = 1/3, E[x^2] = 1/3,
// s_xx = 2/9. Source y = x / 2 + 1/4: mu_y = 5/12, s_yy = s_xx / 4 = 1/18,
// s_xy = s_xx / 2 = 1/9.
TEST(SsimLoss, OneWindowByHand) {
  Image target(3, 3, 1, 0.0f), source(3, 3, 1, 0.25f);
  for (int x = 0; x < 3; ++x) {
    target.at(0, 1, x) = 1.0f;
    source.at(0, 1, x) = 0.75f;
  }
  const double mu_x = 1.0 / 3, mu_y = 5.0 / 12, s_xx = 2.0 / 9, s_yy = 1.0 / 18, s_xy = 1.0 / 9;
  const double ssim = (2 * mu_x * mu_y + kC1) * (2 * s_xy + kC2) /
                      ((mu_x * mu_x + mu_y * mu_y + kC1) * (s_xx + s_yy + kC2));
  const double expected = (1.0 - ssim) / 2.0;
  ASSERT_GT(expected, 0.01);
  const std::vector<double> d(9, 0.0);
  std::vector<double> loss_map(9, -1.0);
  for (View view : {View::kLeft, View::kRight}) {
    EXPECT_NEAR(SsimForward(target, source, view, d.data(), 1.0, loss_map.data(), nullptr), expected, 1e-14);
    EXPECT_NEAR(loss_map[4], expected, 1e-14);
    EXPECT_EQ(loss_map[0], 0.0);  // no window on the border

    // The functor of the centre pixel gives the same value.
    std::unique_ptr<ceres::CostFunction> cost(
        SsimCost::Create(view, target, std::make_shared<const Image>(source), 1, 1));
    std::vector<const double*> blocks;
    for (const double& v : d) blocks.push_back(&v);
    double residual = 0.0;
    ASSERT_TRUE(cost->Evaluate(blocks.data(), &residual, nullptr));
    EXPECT_NEAR(residual, expected, 1e-14);
  }
}

// right(x) = left(x + 2): the left view reconstructed from I_r at x - d_l is exact at
// d_l = 2 px wherever the window's samples stay inside, the right view from I_l at
// x + d_r at d_r = 2 px; the wrong sign is not.
TEST(SsimLoss, BothViewsWarpAsViewReconstruction) {
  const int w = 40, h = 10, shift = 2;
  const Image left = testing::TexturedImage(w, h, 3, 6);
  const Image right = testing::ShiftLeftByDisparity(left, shift);
  const std::vector<double> d(w * h, static_cast<double>(shift)), wrong(w * h, -static_cast<double>(shift));
  std::vector<double> map(w * h);
  SsimForward(left, right, View::kLeft, d.data(), 1.0, map.data(), nullptr);
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1 + shift; x < w - 1; ++x) EXPECT_NEAR(map[y * w + x], 0.0, 1e-12) << x << ", " << y;
  EXPECT_GT(SsimForward(left, right, View::kLeft, wrong.data(), 1.0, static_cast<double*>(nullptr), nullptr), 1e-3);

  SsimForward(right, left, View::kRight, d.data(), 1.0, map.data(), nullptr);
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1; x < w - 1 - shift; ++x) EXPECT_NEAR(map[y * w + x], 0.0, 1e-12) << x << ", " << y;
  EXPECT_GT(SsimForward(right, left, View::kRight, wrong.data(), 1.0, static_cast<double*>(nullptr), nullptr), 1e-3);
}

TEST(SsimLoss, FloatPathMatchesDoublePath) {
  const int w = 33, h = 17;
  const Image left = testing::TexturedImage(w, h, 3, 2), right = testing::TexturedImage(w, h, 3, 3);
  const std::vector<double> dd = RandomDisparity(w * h, -0.1, 0.4, 7);  // fractions, 33 px per unit
  const std::vector<float> df(dd.begin(), dd.end());
  for (View view : {View::kLeft, View::kRight}) {
    SsimCache cd, cf;
    std::vector<double> gd(dd.size(), 0.0);
    std::vector<float> gf(dd.size(), 0.0f);
    const double vd = SsimForward(left, right, view, dd.data(), w, static_cast<double*>(nullptr), &cd);
    const double vf = SsimForward(left, right, view, df.data(), w, static_cast<float*>(nullptr), &cf);
    SsimBackward(cd, 0.5, gd.data());
    SsimBackward(cf, 0.5, gf.data());
    EXPECT_EQ(vf, vd);  // same double arithmetic on the same values
    double max_g = 0.0;
    for (double g : gd) max_g = std::max(max_g, std::abs(g));
    ASSERT_GT(max_g, 0.0);
    for (std::size_t k = 0; k < gd.size(); ++k) EXPECT_NEAR(gf[k], gd[k], 1e-6 * max_g);
  }
}

class SsimL1Total : public ::testing::Test {
 protected:
  void SetUp() override {
    const Image left = testing::TexturedImage(64, 32, 3, 8);
    pyramid_ = BuildStereoPyramid(left, testing::ShiftLeftByDisparity(left, 4));
    for (int s = 0; s < kPyramidLevels; ++s) {
      const std::size_t plane = pyramid_.left[s].plane_size();
      disparity_[s].resize(2 * plane);
      for (std::size_t k = 0; k < 2 * plane; ++k)
        disparity_[s][k] = static_cast<float>(0.06 + 0.03 * std::sin(0.29 * static_cast<double>(k)));
    }
    options_.appearance = AppearanceLoss::kSsimL1;
  }
  // Returns the terms; *grad: the gradient of every scale, concatenated.
  template <typename T>
  LossTerms Run(const StereoLossOptions& options, std::vector<T>* grad, std::vector<T>* lpm = nullptr) const {
    std::array<std::vector<T>, kPyramidLevels> d, g;
    std::array<const T*, kPyramidLevels> dp;
    std::array<T*, kPyramidLevels> gp;
    for (int s = 0; s < kPyramidLevels; ++s) {
      d[s].assign(disparity_[s].begin(), disparity_[s].end());
      g[s].assign(d[s].size(), T(0));
      dp[s] = d[s].data();
      gp[s] = g[s].data();
    }
    if (lpm != nullptr) lpm->assign(pyramid_.left[0].plane_size(), T(-1));
    const LossTerms terms = StereoLossForwardBackward<T>(pyramid_, dp, gp, 1.0, options,
                                                         lpm != nullptr ? lpm->data() : nullptr);
    grad->clear();
    for (const auto& gs : g) grad->insert(grad->end(), gs.begin(), gs.end());
    return terms;
  }
  StereoPyramid pyramid_;
  std::array<std::vector<double>, kPyramidLevels> disparity_;
  StereoLossOptions options_;
};

TEST_F(SsimL1Total, TotalIsTheAppearanceTermPlusSmoothnessAndConsistency) {
  std::vector<double> grad, lpm;
  const LossTerms t = Run(options_, &grad, &lpm);
  EXPECT_GT(t.ssim, 0.0);
  EXPECT_GT(t.pm, 0.0);  // still computed: the ConfidenceNet target
  for (double v : lpm) EXPECT_GE(v, 0.0);
  EXPECT_NEAR(t.total, 0.85 * t.ssim + 0.15 * t.vr + 0.1 * t.ds + 1.0 * t.dc, 1e-15);

  // The fused per-scale L_SSIM is the layer's mean over the two views.
  for (int s = 0; s < kPyramidLevels; ++s) {
    const int w = pyramid_.width(s);
    const std::size_t plane = pyramid_.left[s].plane_size();
    const double left = SsimForward(pyramid_.colour(View::kLeft, s), pyramid_.colour(View::kRight, s), View::kLeft,
                                    disparity_[s].data(), w, static_cast<double*>(nullptr), nullptr);
    const double right = SsimForward(pyramid_.colour(View::kRight, s), pyramid_.colour(View::kLeft, s),
                                     View::kRight, disparity_[s].data() + plane, w, static_cast<double*>(nullptr),
                                     nullptr);
    EXPECT_NEAR(t.per_scale[s].ssim, (left + right) / 2, 1e-15) << s;
  }

  // The paper's appearance loss leaves L_SSIM out.
  std::vector<double> paper_grad;
  EXPECT_EQ(Run(StereoLossOptions{}, &paper_grad).ssim, 0.0);
}

TEST_F(SsimL1Total, PatchMatchingAndViewReconstructionWeightsDoNotEnter) {
  std::vector<double> grad, other_grad;
  const LossTerms t = Run(options_, &grad);
  StereoLossOptions other = options_;
  other.weights.pm = 3.0;
  other.weights.vr = 0.25;
  const LossTerms u = Run(other, &other_grad);
  EXPECT_EQ(u.total, t.total);
  EXPECT_EQ(other_grad, grad);
  other.ssim_alpha = 0.5;
  EXPECT_NEAR(Run(other, &other_grad).total, 0.5 * t.ssim + 0.5 * t.vr + 0.1 * t.ds + t.dc, 1e-15);
}

TEST_F(SsimL1Total, FloatPathMatchesDoublePath) {
  std::vector<double> gd;
  std::vector<float> gf;
  const LossTerms td = Run(options_, &gd);
  const LossTerms tf = Run(options_, &gf);
  EXPECT_NEAR(tf.total, td.total, 1e-12 * td.total);
  double max_g = 0.0;
  for (double g : gd) max_g = std::max(max_g, std::abs(g));
  ASSERT_GT(max_g, 0.0);
  for (std::size_t k = 0; k < gd.size(); ++k) EXPECT_NEAR(gf[k], gd[k], 1e-6 * max_g);
}

TEST_F(SsimL1Total, SameResultForAnyThreadCount) {
  const int threads = omp_get_max_threads();
  std::vector<float> first, grad;
  LossTerms first_terms;
  for (int n : {1, 2, 3}) {
    omp_set_num_threads(n);
    const LossTerms t = Run(options_, &grad);
    if (n == 1) {
      first = grad;
      first_terms = t;
    }
    EXPECT_EQ(t.total, first_terms.total);
    EXPECT_EQ(grad, first);
  }
  omp_set_num_threads(threads);
}

TEST(SsimLossErrors, SmallOrMismatchedImagesAreClearErrors) {
  const Image a(2, 5, 3), b(2, 5, 3), c(4, 4, 1), d(4, 4, 3);
  const std::vector<double> disparity(32, 0.0);
  EXPECT_THROW(SsimForward(a, b, View::kLeft, disparity.data(), 1.0, static_cast<double*>(nullptr), nullptr),
               std::invalid_argument);
  EXPECT_THROW(SsimForward(c, d, View::kLeft, disparity.data(), 1.0, static_cast<double*>(nullptr), nullptr),
               std::invalid_argument);

  // 16x16: the 1/8 scale is 2x2, too small for a 3x3 window.
  const StereoPyramid pyramid = BuildStereoPyramid(Image(16, 16, 3, 0.5f), Image(16, 16, 3, 0.5f));
  const ZeroDisparities zero(pyramid);
  StereoLossOptions options;
  EXPECT_NO_THROW(StereoLossForwardBackward<double>(pyramid, zero.values(), {}, 1.0, options));
  options.appearance = AppearanceLoss::kSsimL1;
  try {
    StereoLossForwardBackward<double>(pyramid, zero.values(), {}, 1.0, options);
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scale 3 is 2x2"), std::string::npos) << e.what();
  }
  options.ssim_alpha = 1.5;
  EXPECT_NE(ValidateStereoLossOptions(options).find("SSIM alpha"), std::string::npos);
}

TEST(SsimLossNames, TermNameRoundTrips) {
  EXPECT_EQ(LossTermName(LossTerm::kSsim), "ssim");
  LossTerm term = LossTerm::kNone;
  ASSERT_TRUE(ParseLossTerm("ssim", &term));
  EXPECT_EQ(term, LossTerm::kSsim);
}

}  // namespace
}  // namespace zdepth
