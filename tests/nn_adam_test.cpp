// Adam against the textbook update written out independently (bias-corrected moments), and
// the paper's halfway learning-rate decay through the schedule hook.

#include "src/nn/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "src/nn/learning_rate_schedule.h"

namespace zdepth::nn {
namespace {

TEST(Adam, MatchesTheBiasCorrectedTextbookUpdate) {
  ParameterSet<double> params;
  params.Add("w", {5}, 1, 1);
  params.Allocate();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 5; ++i) params.values()[i] = u(rng);
  std::vector<double> theta(params.values(), params.values() + 5), m(5, 0.0), v(5, 0.0);
  const double lr = 1e-3, b1 = 0.9, b2 = 0.999, eps = 1e-8;
  Adam<double> adam(5, [lr](std::int64_t) { return lr; });
  for (int t = 1; t <= 20; ++t) {
    for (int i = 0; i < 5; ++i) params.gradients()[i] = u(rng) * (i + 1);
    for (int i = 0; i < 5; ++i) {
      const double g = params.gradients()[i];
      m[i] = b1 * m[i] + (1 - b1) * g;
      v[i] = b2 * v[i] + (1 - b2) * g * g;
      const double mhat = m[i] / (1 - std::pow(b1, t)), vhat = v[i] / (1 - std::pow(b2, t));
      theta[i] -= lr * mhat / (std::sqrt(vhat) + eps);
    }
    adam.Step(&params);
    for (int i = 0; i < 5; ++i) ASSERT_NEAR(params.values()[i], theta[i], 1e-12) << "step " << t;
  }
  EXPECT_EQ(adam.step(), 20);
}

TEST(Adam, FloatVectorPathMatchesTheTextbookUpdate) {
  // 1000 entries: the 16-lane path and the scalar tail.
  const int n = 1000;
  ParameterSet<float> params;
  params.Add("w", {n}, 1, 1);
  params.Allocate();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> theta(n), m(n, 0.0), v(n, 0.0);
  for (int i = 0; i < n; ++i) params.values()[i] = static_cast<float>(theta[i] = u(rng));
  const double lr = 1e-2, b1 = 0.9, b2 = 0.999, eps = 1e-8;
  Adam<float> adam(n, [lr](std::int64_t) { return lr; });
  for (int t = 1; t <= 5; ++t) {
    for (int i = 0; i < n; ++i) {
      const float g = static_cast<float>(u(rng));
      params.gradients()[i] = g;
      m[i] = b1 * m[i] + (1 - b1) * g;
      v[i] = b2 * v[i] + (1 - b2) * g * g;
      theta[i] -= lr * (m[i] / (1 - std::pow(b1, t))) / (std::sqrt(v[i] / (1 - std::pow(b2, t))) + eps);
    }
    adam.Step(&params);
  }
  for (int i = 0; i < n; ++i) ASSERT_NEAR(params.values()[i], theta[i], 2e-6) << i;
}

TEST(Adam, TheFirstStepMovesEachParameterByTheLearningRate) {
  // m_hat = g, v_hat = g^2 at t = 1, so every entry moves by lr * g / (|g| + eps) ~ lr sign(g).
  ParameterSet<float> params;
  params.Add("w", {3}, 1, 1);
  params.Allocate();
  const float g[3] = {2.0f, -0.5f, 1e-3f};
  for (int i = 0; i < 3; ++i) params.gradients()[i] = g[i];
  Adam<float> adam(3, HalfwayDecaySchedule{1e-4, 10, 0.5});
  adam.Step(&params);
  EXPECT_NEAR(params.values()[0], -1e-4, 1e-9);
  EXPECT_NEAR(params.values()[1], 1e-4, 1e-9);
  EXPECT_NEAR(params.values()[2], -1e-4, 1e-9);
}

TEST(HalfwayDecaySchedule, KeepsTheBaseRateForTheFirstHalfThenDecays) {
  const HalfwayDecaySchedule s{1e-4, 300, 0.5};
  EXPECT_DOUBLE_EQ(s(1), 1e-4);
  EXPECT_DOUBLE_EQ(s(150), 1e-4);
  EXPECT_DOUBLE_EQ(s(151), 5e-5);
  EXPECT_DOUBLE_EQ(s(300), 5e-5);
  ParameterSet<double> params;
  params.Add("w", {1}, 1, 1);
  params.Allocate();
  Adam<double> adam(1, s);
  double lr = 0;
  for (int t = 0; t < 151; ++t) lr = adam.Step(&params);
  EXPECT_DOUBLE_EQ(lr, 5e-5);
  EXPECT_THROW((HalfwayDecaySchedule{0.0, 10, 0.5})(1), std::invalid_argument);
}

// monodepth: piecewise constant over the global step g = t - 1 with boundaries
// int(3/5 T) and int(4/5 T). T = 10: boundaries 6 and 8, so updates t = 1..7 (g <= 6) use
// the base rate, t = 8, 9 half of it and t = 10 a quarter. T = 7: boundaries 4 and 5.
TEST(MonodepthSchedule, HalvesAtThreeFifthsAndQuartersAtFourFifths) {
  const MonodepthSchedule s{1e-4, 10};
  for (int t = 1; t <= 7; ++t) EXPECT_DOUBLE_EQ(s(t), 1e-4) << t;
  EXPECT_DOUBLE_EQ(s(8), 5e-5);
  EXPECT_DOUBLE_EQ(s(9), 5e-5);
  EXPECT_DOUBLE_EQ(s(10), 2.5e-5);
  const MonodepthSchedule odd{2e-4, 7};
  EXPECT_DOUBLE_EQ(odd(5), 2e-4);
  EXPECT_DOUBLE_EQ(odd(6), 1e-4);
  EXPECT_DOUBLE_EQ(odd(7), 5e-5);
  EXPECT_THROW((MonodepthSchedule{1e-4, 0})(1), std::invalid_argument);
  ScheduleKind kind;
  EXPECT_TRUE(ParseScheduleKind("monodepth", &kind));
  EXPECT_EQ(kind, ScheduleKind::kMonodepth);
  EXPECT_EQ(ScheduleKindName(kind), "monodepth");
  EXPECT_FALSE(ParseScheduleKind("cosine", &kind));
}

TEST(Adam, RejectsAParameterSetOfAnotherSize) {
  ParameterSet<float> params;
  params.Add("w", {4}, 1, 1);
  params.Allocate();
  Adam<float> adam(3, [](std::int64_t) { return 1e-3; });
  EXPECT_THROW(adam.Step(&params), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth::nn
