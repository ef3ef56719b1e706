// DepthNet / ConfidenceNet: sizes against the paper's layer table, the output contract with
// the loss layers, input validation, float (fast kernels) against double (reference loops)
// through the whole network, determinism and workspace reuse.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "src/nn/confidence_net.h"
#include "src/nn/depth_net.h"

namespace zdepth::nn {
namespace {

// The table, written out again here: encoder blocks (k, c), decoder upconv channels
// of stages 7..1, 6 skips (stage j >= 2 takes encoder block j - 1), the upsampled 2-channel
// disparity at stages 3..1, heads at stages 4..1.
const int kK[7] = {7, 5, 3, 3, 3, 3, 3};
const int kC[7] = {32, 64, 128, 256, 512, 512, 512};
const int kD[7] = {512, 512, 256, 128, 64, 32, 16};

struct Counts {
  double params = 0, macs = 0;
  void Conv(double cin, double cout, double k, double out_pixels) {
    params += cin * cout * k * k + cout;
    macs += out_pixels * cin * cout * k * k;
  }
};

// Encoder blocks 1..blocks: conv(k, stride 2) then conv(k, stride 1), at H / 2^i.
void EncoderCounts(int blocks, double h, double w, Counts* c) {
  double cin = 3;
  for (int i = 0; i < blocks; ++i) {
    const double px = (h / std::pow(2.0, i + 1)) * (w / std::pow(2.0, i + 1));
    c->Conv(cin, kC[i], kK[i], px);
    c->Conv(kC[i], kC[i], kK[i], px);
    cin = kC[i];
  }
}

Counts DepthNetCounts(double h, double w) {
  Counts c;
  EncoderCounts(7, h, w, &c);
  double prev = kC[6];
  for (int j = 7; j >= 1; --j) {
    const double px = (h / std::pow(2.0, j - 1)) * (w / std::pow(2.0, j - 1));
    const double dc = kD[7 - j];
    c.Conv(prev, dc, 3, px);
    c.Conv(dc + (j >= 2 ? kC[j - 2] : 0) + (j <= 3 ? 2 : 0), dc, 3, px);
    if (j <= 4) c.Conv(dc, 2, 3, px);
    prev = dc;
  }
  return c;
}

Counts ConfidenceNetCounts(double h, double w) {
  Counts c;
  EncoderCounts(5, h, w, &c);
  double cin = kC[4];
  const int up[5] = {256, 128, 64, 32, 16};
  for (int u = 0; u < 5; ++u) {
    const double px = (h / std::pow(2.0, 4 - u)) * (w / std::pow(2.0, 4 - u));
    c.Conv(cin, up[u], 3, px);
    cin = up[u];
  }
  c.Conv(16, 1, 3, h * w);
  return c;
}

TEST(DepthNet, ParameterAndMacCountsFollowThePaperTable) {
  DepthNet<float> net;
  const Counts expected = DepthNetCounts(256, 512);
  EXPECT_EQ(static_cast<double>(net.parameter_count()), expected.params);
  EXPECT_DOUBLE_EQ(net.MacsPerImage(256, 512), expected.macs);
  // The figures the issue quotes: 31.6 M parameters, 11.61 GMAC per 512 x 256 image.
  EXPECT_NEAR(expected.params / 1e6, 31.6, 0.05);
  EXPECT_NEAR(expected.macs / 1e9, 11.61, 0.005);
  // MACs scale with the pixel count.
  EXPECT_DOUBLE_EQ(net.MacsPerImage(128, 256), expected.macs / 4);

  ConfidenceNet<float> conf;
  const Counts cexp = ConfidenceNetCounts(256, 512);
  EXPECT_EQ(static_cast<double>(conf.parameter_count()), cexp.params);
  EXPECT_DOUBLE_EQ(conf.MacsPerImage(256, 512), cexp.macs);
  EXPECT_NEAR(cexp.params / 1e6, 6.43, 0.005);
}

std::vector<float> RandomImage(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

TEST(DepthNet, OutputsTwoDisparityChannelsPerScaleAsAFractionOfWidth) {
  DepthNet<float> net(DepthNetConfig::Tiny());
  net.parameters().InitGlorot(3);
  const int n = 2, h = 128, w = 256;
  const auto input = RandomImage(static_cast<std::size_t>(n) * 3 * h * w, 1);
  net.Forward(input.data(), n, h, w);
  for (int s = 0; s < kDisparityScales; ++s) {
    const Tensor<float>& d = net.disparity(s);
    EXPECT_EQ(d.shape, (TensorShape{n, 2, h >> s, w >> s})) << "scale " << s;
    for (std::size_t i = 0; i < d.count(); ++i) {
      ASSERT_GT(d.data()[i], 0.0f);
      ASSERT_LT(d.data()[i], 0.3f);  // 0.3 sigmoid
    }
  }
  ConfidenceNet<float> conf(ConfidenceNetConfig::Tiny());
  conf.parameters().InitGlorot(4);
  conf.Forward(input.data(), n, h, w);
  EXPECT_EQ(conf.confidence().shape, (TensorShape{n, 1, h, w}));
  for (std::size_t i = 0; i < conf.confidence().count(); ++i) {
    ASSERT_GT(conf.confidence().data()[i], 0.0f);
    ASSERT_LT(conf.confidence().data()[i], 1.0f);
  }
}

TEST(DepthNet, RejectsSidesThatAreNotMultiplesOf128) {
  DepthNet<float> net(DepthNetConfig::Tiny());
  const std::vector<float> input(3 * 128 * 200);
  try {
    net.Forward(input.data(), 1, 128, 200);
    FAIL() << "200 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("multiples of 128"), std::string::npos) << e.what();
  }
  EXPECT_THROW(net.Forward(input.data(), 0, 128, 128), std::invalid_argument);
  ConfidenceNet<float> conf(ConfidenceNetConfig::Tiny());
  EXPECT_THROW(conf.Forward(input.data(), 1, 96, 100), std::invalid_argument);
  EXPECT_THROW(net.Backward(), std::logic_error);  // nothing to differentiate yet
}

// Same weights and input in float and double: outputs and every parameter gradient agree to
// float precision, so the fast kernels and the network plumbing match the reference loops.
TEST(DepthNet, FloatKernelsMatchTheDoubleReferenceEndToEnd) {
  DepthNet<double> ref(DepthNetConfig::Tiny());
  DepthNet<float> fast(DepthNetConfig::Tiny());
  ref.parameters().InitGlorot(11);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (const auto& e : ref.parameters().entries())
    if (e.fan_in == 0)
      for (std::size_t i = 0; i < e.count; ++i) ref.parameters().values()[e.offset + i] = u(rng);
  for (std::size_t i = 0; i < ref.parameter_count(); ++i)
    fast.parameters().values()[i] = static_cast<float>(ref.parameters().values()[i]);
  const int n = 2, h = 128, w = 256;
  const auto input = RandomImage(static_cast<std::size_t>(n) * 3 * h * w, 5);
  const std::vector<double> input_d(input.begin(), input.end());
  ref.Forward(input_d.data(), n, h, w);
  fast.Forward(input.data(), n, h, w);
  ref.parameters().ZeroGradients();
  fast.parameters().ZeroGradients();
  for (int s = 0; s < kDisparityScales; ++s) {
    const auto& a = fast.disparity(s);
    const auto& b = ref.disparity(s);
    double err = 0;
    for (std::size_t i = 0; i < a.count(); ++i) err = std::max(err, std::abs(a.data()[i] - b.data()[i]));
    EXPECT_LT(err, 1e-6) << "scale " << s;
    std::mt19937 g(10 + s);
    std::uniform_real_distribution<double> ug(-1, 1);
    for (std::size_t i = 0; i < a.count(); ++i) {
      const double v = ug(g);
      ref.disparity_gradient(s).data()[i] = v;
      fast.disparity_gradient(s).data()[i] = static_cast<float>(v);
    }
  }
  ref.Backward();
  fast.Backward();
  for (const auto& e : ref.parameters().entries()) {
    double scale = 1e-30, err = 0;
    for (std::size_t i = 0; i < e.count; ++i) {
      const double b = ref.parameters().gradients()[e.offset + i];
      scale = std::max(scale, std::abs(b));
      err = std::max(err, std::abs(fast.parameters().gradients()[e.offset + i] - b));
    }
    EXPECT_LT(err / scale, 2e-4) << e.name;
  }
}

TEST(DepthNet, StepsAreDeterministicAndReuseTheirBuffers) {
  auto run = [](std::vector<float>* grads, std::size_t* allocations_after) {
    DepthNet<float> net(DepthNetConfig::Tiny());
    net.parameters().InitGlorot(21);
    const auto input = RandomImage(2 * 3 * 128 * 128, 9);
    std::size_t after_first = 0;
    for (int step = 0; step < 3; ++step) {
      net.Forward(input.data(), 2, 128, 128);
      net.parameters().ZeroGradients();
      for (int s = 0; s < kDisparityScales; ++s) {
        Tensor<float>& g = net.disparity_gradient(s);
        for (std::size_t i = 0; i < g.count(); ++i) g.data()[i] = net.disparity(s).data()[i] - 0.1f;
      }
      net.Backward();
      if (step == 0) after_first = net.workspace_allocations();
    }
    grads->assign(net.parameters().gradients(), net.parameters().gradients() + net.parameter_count());
    *allocations_after = net.workspace_allocations() - after_first;
  };
  std::vector<float> a, b;
  std::size_t extra_a = 0, extra_b = 0;
  run(&a, &extra_a);
  run(&b, &extra_b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(extra_a, 0u) << "steps 2 and 3 allocated";
  double norm = 0;
  for (float v : a) norm += std::abs(v);
  EXPECT_GT(norm, 0.0);
}

TEST(ParameterSet, GlorotUniformBoundsVarianceAndSeed) {
  DepthNet<float> a, b;
  a.parameters().InitGlorot(1);
  b.parameters().InitGlorot(1);
  ASSERT_EQ(0, std::memcmp(a.parameters().values(), b.parameters().values(), a.parameter_count() * sizeof(float)));
  b.parameters().InitGlorot(2);
  EXPECT_NE(0, std::memcmp(a.parameters().values(), b.parameters().values(), a.parameter_count() * sizeof(float)));
  for (const auto& e : a.parameters().entries()) {
    const float* v = a.parameters().values() + e.offset;
    if (e.fan_in == 0) {
      for (std::size_t i = 0; i < e.count; ++i) ASSERT_EQ(v[i], 0.0f) << e.name;
      continue;
    }
    const double bound = std::sqrt(6.0 / (e.fan_in + e.fan_out));
    double sq = 0;
    for (std::size_t i = 0; i < e.count; ++i) {
      ASSERT_LE(std::abs(v[i]), bound) << e.name;
      sq += static_cast<double>(v[i]) * v[i];
    }
    if (e.count > 10000) {
      EXPECT_NEAR(sq / e.count / (bound * bound / 3.0), 1.0, 0.05) << e.name;  // U(-a, a): a^2 / 3
    }
  }
}

}  // namespace
}  // namespace zdepth::nn
