// The multi-scale training loss of one item (StereoLossForwardBackward): its minimum at
// the disparity a synthetic pair was made with, the paper's weights and means, the
// confidence target, the float path against the double path, thread-count
// independence, gradient accumulation, and clear errors for bad input.

#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/losses/patch_matching_loss.h"
#include "src/losses/stereo_loss.h"
#include "src/losses/stereo_pyramid.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

constexpr int kW = 128, kH = 64, kShift = 8;  // 8 px at full scale = 4, 2, 1 px below

template <typename T>
struct Disparities {
  std::array<std::vector<T>, kPyramidLevels> value, grad;
  Disparities(const StereoPyramid& p, double left_fraction, double right_fraction) {
    for (int s = 0; s < kPyramidLevels; ++s) {
      const std::size_t plane = p.left[s].plane_size();
      value[s].assign(2 * plane, static_cast<T>(right_fraction));
      std::fill(value[s].begin(), value[s].begin() + plane, static_cast<T>(left_fraction));
      grad[s].assign(2 * plane, T(0));
    }
  }
  std::array<const T*, kPyramidLevels> values() const {
    return {value[0].data(), value[1].data(), value[2].data(), value[3].data()};
  }
  std::array<T*, kPyramidLevels> grads() { return {grad[0].data(), grad[1].data(), grad[2].data(), grad[3].data()}; }
  double GradSum() const {
    double sum = 0.0;
    for (const auto& g : grad)
      for (T v : g) sum += v;
    return sum;
  }
};

class StereoLoss : public ::testing::Test {
 protected:
  void SetUp() override {
    const Image left = testing::TexturedImage(kW, kH, 3, 8);
    pyramid_ = BuildStereoPyramid(left, testing::ShiftLeftByDisparity(left, kShift));
  }
  LossTerms At(double pixels_at_full, Disparities<double>* d = nullptr) const {
    Disparities<double> local(pyramid_, pixels_at_full / kW, pixels_at_full / kW);
    Disparities<double>& dd = d != nullptr ? *d : local;
    return StereoLossForwardBackward<double>(pyramid_, dd.values(), dd.grads(), 1.0, StereoLossOptions{});
  }
  StereoPyramid pyramid_;
};

TEST_F(StereoLoss, TotalIsMinimalAtTheTrueDisparityOnEveryScale) {
  const LossTerms truth = At(kShift);
  // Equal constant fields: no smoothness or consistency cost at all.
  EXPECT_EQ(truth.ds, 0.0);
  EXPECT_EQ(truth.dc, 0.0);
  for (double off : {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0}) {
    const LossTerms other = At(kShift + off);
    EXPECT_LT(truth.total, other.total) << off;
    EXPECT_LT(truth.pm, other.pm) << off;
    EXPECT_LT(truth.vr, other.vr) << off;
    for (int s = 0; s < kPyramidLevels; ++s) EXPECT_LT(truth.per_scale[s].vr, other.per_scale[s].vr) << off << " " << s;
  }
  // The derivative along a uniform change of both fields changes sign across the truth.
  Disparities<double> below(pyramid_, (kShift - 0.5) / kW, (kShift - 0.5) / kW);
  Disparities<double> above(pyramid_, (kShift + 0.5) / kW, (kShift + 0.5) / kW);
  At(kShift - 0.5, &below);
  At(kShift + 0.5, &above);
  EXPECT_LT(below.GradSum(), 0.0);
  EXPECT_GT(above.GradSum(), 0.0);
}

TEST_F(StereoLoss, PaperWeightsAndMeansOverScales) {
  const LossTerms t = At(kShift + 1.3);
  EXPECT_NEAR(t.total, 0.5 * t.pm + 1.0 * t.vr + 0.1 * t.ds + 1.0 * t.dc, 1e-15);
  double pm = 0.0, vr = 0.0;
  for (const ScaleLossTerms& s : t.per_scale) pm += s.pm / 4.0, vr += s.vr / 4.0;
  EXPECT_NEAR(t.pm, pm, 1e-15);
  EXPECT_NEAR(t.vr, vr, 1e-15);
  const StereoLossOptions defaults;
  EXPECT_EQ(defaults.patch_sizes, (std::array<int, 4>{5, 5, 7, 9}));
}

// With identical views and zero disparity the two views' patch costs are equal, so the
// full-scale patch matching term is the mean of the left view's per-pixel map.
TEST(StereoLossTarget, LeftPatchMatchingMapIsTheFullScaleTerm) {
  const Image image = testing::TexturedImage(64, 32, 3, 2);
  const StereoPyramid pyramid = BuildStereoPyramid(image, image);
  Disparities<float> d(pyramid, 0.0, 0.0);
  std::vector<float> lpm(64 * 32, -1.0f);
  const LossTerms t =
      StereoLossForwardBackward<float>(pyramid, d.values(), d.grads(), 1.0, StereoLossOptions{}, lpm.data());
  double mean = 0.0;
  for (float v : lpm) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
    mean += v / lpm.size();
  }
  EXPECT_NEAR(t.per_scale[0].pm, mean, 1e-6);
}

TEST_F(StereoLoss, FloatPathMatchesDoublePath) {
  Disparities<double> dd(pyramid_, 7.3 / kW, 6.1 / kW);
  Disparities<float> df(pyramid_, 7.3 / kW, 6.1 / kW);
  // Non-constant fields so that every term has a gradient.
  for (int s = 0; s < kPyramidLevels; ++s)
    for (std::size_t k = 0; k < dd.value[s].size(); ++k) {
      const float v = static_cast<float>(dd.value[s][k] * (1.0 + 0.2 * std::sin(0.37 * k)));
      df.value[s][k] = v;
      dd.value[s][k] = v;
    }
  const LossTerms td = StereoLossForwardBackward<double>(pyramid_, dd.values(), dd.grads(), 0.25, {});
  const LossTerms tf = StereoLossForwardBackward<float>(pyramid_, df.values(), df.grads(), 0.25, {});
  EXPECT_NEAR(tf.total, td.total, 1e-12 * td.total);  // same double arithmetic, float I/O
  for (int s = 0; s < kPyramidLevels; ++s) {
    double max_g = 0.0;
    for (double g : dd.grad[s]) max_g = std::max(max_g, std::abs(g));
    ASSERT_GT(max_g, 0.0);
    for (std::size_t k = 0; k < dd.grad[s].size(); ++k) EXPECT_NEAR(df.grad[s][k], dd.grad[s][k], 1e-6 * max_g);
  }
}

TEST_F(StereoLoss, SameResultForAnyThreadCount) {
  const int threads = omp_get_max_threads();
  std::vector<LossTerms> terms;
  std::vector<std::vector<float>> grads;
  for (int n : {1, 2, 3}) {
    omp_set_num_threads(n);
    Disparities<float> d(pyramid_, 7.3 / kW, 6.1 / kW);
    for (int s = 0; s < kPyramidLevels; ++s)
      for (std::size_t k = 0; k < d.value[s].size(); ++k) d.value[s][k] *= static_cast<float>(1.0 + 0.3 * std::cos(0.11 * k));
    terms.push_back(StereoLossForwardBackward<float>(pyramid_, d.values(), d.grads(), 1.0, {}));
    grads.push_back(d.grad[0]);
  }
  omp_set_num_threads(threads);
  for (std::size_t i = 1; i < terms.size(); ++i) {
    EXPECT_EQ(terms[i].total, terms[0].total);
    EXPECT_EQ(grads[i], grads[0]);
  }
}

TEST_F(StereoLoss, GradientsAccumulateAndForwardOnlyGivesTheSameValues) {
  Disparities<double> d(pyramid_, 7.3 / kW, 6.1 / kW);
  const LossTerms once = StereoLossForwardBackward<double>(pyramid_, d.values(), d.grads(), 0.5, {});
  const std::vector<double> g1 = d.grad[1];
  StereoLossForwardBackward<double>(pyramid_, d.values(), d.grads(), 0.5, {});
  for (std::size_t k = 0; k < g1.size(); ++k) EXPECT_DOUBLE_EQ(d.grad[1][k], 2.0 * g1[k]);
  const LossTerms forward = StereoLossForwardBackward<double>(pyramid_, d.values(), {}, 0.5, {});
  EXPECT_EQ(forward.total, once.total);
}

// The left full-scale weight omega (issue 25's diagnostic), from its definition
// L_X^{0,left} = 1 / (H_0 W_0) sum omega l_X:
// - omega = 3 everywhere adds 2 L_PM^{0,left} / 2 to the scale's mean over the two views,
//   L_PM^{0,left} being the mean of the unweighted confidence-target map;
// - the weighted total's derivative at a pixel of weight 5, one of weight 0 and one of
//   weight 1 matches central differences, and the unweighted derivative at the weight-5
//   pixel does not (the negative control);
// - other scales and the right view are untouched.
TEST_F(StereoLoss, LeftWeightScalesEachPixelsAppearanceTerms) {
  const std::size_t pixels = static_cast<std::size_t>(kW) * kH;
  Disparities<double> d(pyramid_, 7.3 / kW, 6.1 / kW);
  for (int s = 0; s < kPyramidLevels; ++s)
    for (std::size_t k = 0; k < d.value[s].size(); ++k) d.value[s][k] *= 1.0 + 0.2 * std::sin(0.37 * k);
  std::vector<double> lpm(pixels);
  const LossTerms plain = StereoLossForwardBackward<double>(pyramid_, d.values(), d.grads(), 1.0, {}, lpm.data());
  const std::vector<double> plain_grad = d.grad[0];
  double lpm_mean = 0.0;
  for (double v : lpm) lpm_mean += v / pixels;

  const std::vector<float> threes(pixels, 3.0f);
  const LossTerms three = StereoLossForwardBackward<double>(pyramid_, d.values(), {}, 1.0, {}, nullptr, nullptr,
                                                            threes.data());
  EXPECT_NEAR(three.per_scale[0].pm - plain.per_scale[0].pm, lpm_mean, 1e-12);
  for (int s = 1; s < kPyramidLevels; ++s) EXPECT_EQ(three.per_scale[s].pm, plain.per_scale[s].pm) << s;

  const std::size_t heavy = 20 * kW + 40, zero = 30 * kW + 70, one = 40 * kW + 90;
  std::vector<float> weight(pixels, 1.0f);
  weight[heavy] = 5.0f;
  weight[zero] = 0.0f;
  Disparities<double> g(pyramid_, 0.0, 0.0);
  g.value = d.value;
  StereoLossForwardBackward<double>(pyramid_, g.values(), g.grads(), 1.0, {}, nullptr, nullptr, weight.data());
  const double h = 1e-7;
  auto numeric = [&](std::size_t k) {
    Disparities<double> p = g;
    p.value[0][k] += h;
    const double up = StereoLossForwardBackward<double>(pyramid_, p.values(), {}, 1.0, {}, nullptr, nullptr,
                                                        weight.data()).total;
    p.value[0][k] -= 2 * h;
    const double down = StereoLossForwardBackward<double>(pyramid_, p.values(), {}, 1.0, {}, nullptr, nullptr,
                                                          weight.data()).total;
    return (up - down) / (2 * h);
  };
  for (std::size_t k : {heavy, zero, one}) {
    const double n = numeric(k);
    EXPECT_NEAR(g.grad[0][k], n, 1e-5 * std::abs(n) + 1e-12) << "pixel " << k;
  }
  const double n_heavy = numeric(heavy);
  EXPECT_GT(std::abs(plain_grad[heavy] - n_heavy), 0.1 * std::abs(n_heavy)) << "the unweighted derivative";
  // The right view's full-scale plane is untouched by a left-view weight.
  for (std::size_t k = pixels; k < 2 * pixels; k += 97) EXPECT_DOUBLE_EQ(g.grad[0][k], plain_grad[k]);
}

TEST_F(StereoLoss, NonFiniteDisparityIsAClearError) {
  Disparities<float> d(pyramid_, 0.05, 0.05);
  d.value[2][2 * (kW / 4) * (kH / 4) - 1] = std::numeric_limits<float>::quiet_NaN();
  try {
    StereoLossForwardBackward<float>(pyramid_, d.values(), d.grads(), 1.0, {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
    EXPECT_NE(message.find("scale 2, right view, pixel (31, 15)"), std::string::npos) << message;
  }
}

TEST_F(StereoLoss, InvalidOptionsAreNamed) {
  Disparities<float> d(pyramid_, 0.05, 0.05);
  StereoLossOptions even;
  even.patch_sizes[3] = 8;
  EXPECT_NE(ValidateStereoLossOptions(even).find("patch size of scale 3"), std::string::npos);
  EXPECT_THROW(StereoLossForwardBackward<float>(pyramid_, d.values(), d.grads(), 1.0, even), std::invalid_argument);
  StereoLossOptions negative;
  negative.weights.ds = -0.1;
  EXPECT_NE(ValidateStereoLossOptions(negative).find("w_d"), std::string::npos);
  StereoLossOptions eps;
  eps.zncc_epsilon = 0.0;
  EXPECT_NE(ValidateStereoLossOptions(eps).find("epsilon"), std::string::npos);
  EXPECT_EQ(ValidateStereoLossOptions(StereoLossOptions{}), "");
}

TEST(StereoPyramidBuild, SizesAndErrors) {
  const Image a = testing::TexturedImage(128, 64, 3, 1);
  const StereoPyramid p = BuildStereoPyramid(a, a);
  for (int s = 0; s < kPyramidLevels; ++s) {
    EXPECT_EQ(p.width(s), 128 >> s);
    EXPECT_EQ(p.height(s), 64 >> s);
    EXPECT_EQ(p.left_grey[s].channels, 1);
    // Edge weight between two pixels of the level, from the colour image (Eq. 6).
    const Image& c = p.left[s];
    double grad = 0.0;
    for (int ch = 0; ch < 3; ++ch) grad += std::abs(c.at(ch, 1, 2) - c.at(ch, 1, 1)) / 3.0;
    EXPECT_NEAR(p.left_edges[s].x[1 * c.width + 1], std::exp(-grad), 1e-12);
    EXPECT_EQ(p.left_edges[s].x[1 * c.width + c.width - 1], 0.0);  // no right neighbour
  }
  // Rebuilt in place from a bigger pair: the same as built fresh.
  StereoPyramid reused = BuildStereoPyramid(testing::TexturedImage(256, 128, 3, 7), testing::TexturedImage(256, 128, 3, 8));
  BuildStereoPyramid(a, a, &reused);
  for (int s = 0; s < kPyramidLevels; ++s) {
    EXPECT_EQ(reused.right[s].data, p.right[s].data);
    EXPECT_EQ(reused.right_grey[s].data, p.right_grey[s].data);
    EXPECT_EQ(reused.right_edges[s].y, p.right_edges[s].y);
    EXPECT_EQ(reused.width(s), p.width(s));
  }
  EXPECT_THROW(BuildStereoPyramid(a, testing::TexturedImage(128, 60, 3, 1)), std::invalid_argument);
  EXPECT_THROW(BuildStereoPyramid(a, testing::TexturedImage(128, 64, 1, 1)), std::invalid_argument);
  EXPECT_THROW(BuildStereoPyramid(testing::TexturedImage(12, 12, 3, 1), testing::TexturedImage(12, 12, 3, 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
