// The decoder's fused "upconv" pass (conv2d.h, Conv2dUpsampledForward / Backward): the 3x3
// convolution of nearest_x2(x) computed from x by the 4 output parities' 2 x 2 taps. It must
// equal upsampling x and convolving in double (an independent path: Upsample2xForward, then
// the reference convolution; the backward through the reference and Upsample2xBackward), and
// its float gradients must match central differences of its own float forward.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/common/uniform_values.h"
#include "src/nn/conv2d.h"
#include "src/nn/conv2d_reference.h"
#include "src/nn/conv_blocked.h"
#include "src/nn/conv_kernel_choice.h"
#include "src/nn/upsample.h"
#include "tests/conv_layout_scope.h"
#include "tests/linear_finite_differences.h"
#include "tests/scaled_error.h"

namespace zdepth::nn {
namespace {


struct Case {
  int batch, ci, h, w, co;  // x (batch, ci, h, w); the conv runs at 2h x 2w
  Activation act;
  bool accumulate;
};

Conv2dShape ShapeOf(const Case& c) {
  return Conv2dShape::Make(c.batch, c.ci, 2 * c.h, 2 * c.w, c.co, 3, 1, c.act,
                           c.act == Activation::kSigmoid ? 0.3 : 1.0);
}

// The fused passes of this build: on 8-lane blocks, and on 16-lane ones (conv_blocked.h,
// lanes16) on AVX-512F builds. Each test runs for every one, forced (conv_kernel_choice.h).
std::vector<ConvKernel> FusedWidths() {
  std::vector<ConvKernel> widths = {ConvKernel::kFused};
  if (lanes16::BlockedUpsampledConvAvailable(Conv2dShape::Make(1, 32, 8, 8, 16, 3, 1)))
    widths.push_back(ConvKernel::kFused16);
  return widths;
}

class ForcedFusion {
 public:
  explicit ForcedFusion(ConvKernel kernel) { ForceConvKernel(ConvPass::kUpsampledFused, kernel); }
  ~ForcedFusion() { ForceConvKernel(ConvPass::kUpsampledFused, std::nullopt); }
  ForcedFusion(const ForcedFusion&) = delete;
  ForcedFusion& operator=(const ForcedFusion&) = delete;
};

TEST(Conv2dUpsampled, MatchesUpsamplingThenTheReferenceConvolution) {
  const Conv2dShape any = ShapeOf({1, 32, 4, 4, 16, Activation::kElu, false});
#if !(defined(__AVX2__) && defined(__FMA__))
  ASSERT_FALSE(Conv2dUpsampledAvailable(any));
  return;
#endif
  ASSERT_TRUE(Conv2dUpsampledAvailable(any));
  EXPECT_FALSE(Conv2dUpsampledAvailable(Conv2dShape::Make(1, 32, 8, 8, 16, 5, 1)));  // 5x5
  EXPECT_FALSE(Conv2dUpsampledAvailable(Conv2dShape::Make(1, 32, 8, 8, 16, 3, 2)));  // stride 2
  EXPECT_FALSE(Conv2dUpsampledAvailable(Conv2dShape::Make(1, 32, 8, 9, 16, 3, 1)));  // odd width
  // The decoder's routing: in the blocked layout, x of >= 32 columns (upconv4 at 512 x 256:
  // 32); never in the row layout.
  {
    const ConvLayoutScope blocked(ConvLayout::kBlocked);
    EXPECT_TRUE(Conv2dUpsampledFused(Conv2dShape::Make(1, 256, 32, 64, 128, 3, 1)));
    EXPECT_FALSE(Conv2dUpsampledFused(Conv2dShape::Make(1, 512, 16, 32, 256, 3, 1)));  // upconv5
  }
  {
    const ConvLayoutScope rows(ConvLayout::kRows);
    EXPECT_FALSE(Conv2dUpsampledFused(Conv2dShape::Make(1, 256, 32, 64, 128, 3, 1)));
  }
  // Channels off the blocks (a last block of 1 or 2 on either width), every tile group (1, 2,
  // 4 output blocks; on 16 lanes the 4 from 70 channels), rows shorter than a tile and with
  // tails, dx overwritten and added to.
  const Case cases[] = {
      {2, 32, 5, 7, 16, Activation::kElu, false},     {1, 18, 4, 9, 33, Activation::kIdentity, true},
      {1, 40, 3, 3, 8, Activation::kSigmoid, false},  {2, 9, 6, 13, 20, Activation::kElu, true},
      {1, 64, 2, 16, 32, Activation::kElu, false},    {3, 17, 4, 4, 1, Activation::kIdentity, true},
      {1, 20, 3, 7, 70, Activation::kElu, true},
  };
  for (const ConvKernel fused : FusedWidths()) {
    SCOPED_TRACE(ConvKernelName(fused));
    const ForcedFusion width(fused);
    for (const Case& c : cases) {
      const Conv2dShape s = ShapeOf(c);
      SCOPED_TRACE(s.ToString());
      ASSERT_TRUE(Conv2dUpsampledAvailable(s));
      std::mt19937 rng(5 + c.w * 7 + c.ci);
      const std::size_t x_count = static_cast<std::size_t>(c.batch) * c.ci * c.h * c.w;
      const auto x = UniformValues(x_count, -1.0, 1.0, &rng);
      const auto w = UniformValues(s.weight_count(), -0.3, 0.3, &rng);
      const auto b = UniformValues(s.out_channels, -0.2, 0.2, &rng);
      const auto g = UniformValues(s.out_count(), -1.0, 1.0, &rng);
      const auto dx0 = UniformValues(x_count, -1.0, 1.0, &rng);
      // Reference: u = nearest_x2(x), the reference convolution, its backward, then the upsampling's.
      std::vector<double> u(s.in_count()), out_ref(s.out_count()), du(s.in_count());
      Upsample2xForward(x.data(), u.data(), static_cast<std::size_t>(c.batch) * c.ci, c.h, c.w);
      Conv2dForwardReference(s, u.data(), w.data(), b.data(), out_ref.data());
      std::vector<double> g_ref = g, dw_ref(s.weight_count(), 0.5), db_ref(s.out_channels, 0.25), dx_ref = dx0;
      Conv2dBackwardReference(s, u.data(), w.data(), out_ref.data(), g_ref.data(), du.data(), false, dw_ref.data(),
                              db_ref.data());
      Upsample2xBackward(du.data(), dx_ref.data(), static_cast<std::size_t>(c.batch) * c.ci, c.h, c.w, c.accumulate);

      const auto xf = ToFloat(x), wf = ToFloat(w), bf = ToFloat(b);
      ConvWorkspace ws;
      std::vector<float> out(s.out_count());
      Conv2dUpsampledForward(s, xf.data(), wf.data(), bf.data(), out.data(), &ws);
      EXPECT_LT(ScaledError(out, out_ref), 2e-6);
      std::vector<float> gf = ToFloat(g), dx = ToFloat(dx0), dw(s.weight_count(), 0.5f), db(s.out_channels, 0.25f);
      Conv2dUpsampledBackward(s, xf.data(), wf.data(), out.data(), gf.data(), dx.data(), c.accumulate, dw.data(),
                              db.data(), &ws);
      EXPECT_LT(ScaledError(dx, dx_ref), 2e-6) << "dL/dx";
      EXPECT_LT(ScaledError(dw, dw_ref), 2e-6) << "dL/dW";
      EXPECT_LT(ScaledError(db, db_ref), 2e-6) << "dL/db";
      // dx null (dW and db only) gives the same dW.
      std::vector<float> g2 = ToFloat(g), dw2(s.weight_count(), 0.5f), db2(s.out_channels, 0.25f);
      Conv2dUpsampledBackward(s, xf.data(), wf.data(), out.data(), g2.data(), nullptr, false, dw2.data(), db2.data(),
                              &ws);
      EXPECT_EQ(dw2, dw);
    }
  }
}

// L = sum(r * out) with identity activation is linear in W and x: central differences of the
// float forward are exact up to rounding. Returns max |analytic_factor * analytic - fd| / max |fd|.
double FiniteDifferenceError(const Case& c, double analytic_factor) {
  const Conv2dShape s = ShapeOf(c);
  std::mt19937 rng(31 + c.w);
  const std::size_t x_count = static_cast<std::size_t>(c.batch) * c.ci * c.h * c.w;
  const auto x = ToFloat(UniformValues(x_count, -1.0, 1.0, &rng));
  const auto w = ToFloat(UniformValues(s.weight_count(), -0.3, 0.3, &rng));
  const auto b = ToFloat(UniformValues(s.out_channels, -0.2, 0.2, &rng));
  const auto r = ToFloat(UniformValues(s.out_count(), -1.0, 1.0, &rng));
  ConvWorkspace ws;
  std::vector<float> out(s.out_count());
  auto loss = [&](const std::vector<float>& xv, const std::vector<float>& wv) {
    Conv2dUpsampledForward(s, xv.data(), wv.data(), b.data(), out.data(), &ws);
    double sum = 0.0;
    for (std::size_t i = 0; i < out.size(); ++i) sum += static_cast<double>(r[i]) * out[i];
    return sum;
  };
  loss(x, w);
  std::vector<float> g = r, dx(x_count), dw(s.weight_count(), 0.0f), db(s.out_channels, 0.0f);
  Conv2dUpsampledBackward(s, x.data(), w.data(), out.data(), g.data(), dx.data(), false, dw.data(), db.data(), &ws);
  return LinearFiniteDifferenceError(loss, x, w, dx, dw, analytic_factor, &rng);
}

const Case kDifferenceCases[] = {
    {1, 32, 8, 16, 16, Activation::kIdentity, false},  // upconv1's channels
    {2, 20, 4, 6, 40, Activation::kIdentity, false},
};

TEST(Conv2dUpsampled, GradientsMatchFiniteDifferencesOfTheFloatForward) {
#if !(defined(__AVX2__) && defined(__FMA__))
  ASSERT_FALSE(Conv2dUpsampledAvailable(ShapeOf(kDifferenceCases[0])));
  return;
#endif
  for (const ConvKernel fused : FusedWidths()) {
    SCOPED_TRACE(ConvKernelName(fused));
    const ForcedFusion width(fused);
    for (const Case& c : kDifferenceCases) {
      SCOPED_TRACE(ShapeOf(c).ToString());
      EXPECT_LT(FiniteDifferenceError(c, 1.0), 1e-5);
    }
  }
}

TEST(Conv2dUpsampled, FiniteDifferencesRejectAGradientOffByATenthOfAPercent) {
#if !(defined(__AVX2__) && defined(__FMA__))
  ASSERT_FALSE(Conv2dUpsampledAvailable(ShapeOf(kDifferenceCases[0])));
  return;
#endif
  for (const ConvKernel fused : FusedWidths()) {
    SCOPED_TRACE(ConvKernelName(fused));
    const ForcedFusion width(fused);
    for (const Case& c : kDifferenceCases) {
      SCOPED_TRACE(ShapeOf(c).ToString());
      EXPECT_GT(FiniteDifferenceError(c, 1.001), 5e-4);
    }
  }
}

TEST(Conv2dUpsampled, RefusesAShapeWithoutAFusedPass) {
  const Conv2dShape s = Conv2dShape::Make(1, 4, 8, 8, 4, 5, 1);
  std::vector<float> x(4 * 4 * 4), w(s.weight_count()), b(4), out(s.out_count());
  ConvWorkspace ws;
  EXPECT_THROW(Conv2dUpsampledForward(s, x.data(), w.data(), b.data(), out.data(), &ws), std::logic_error);
}

}  // namespace
}  // namespace zdepth::nn
