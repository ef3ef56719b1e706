// The Depth Hints term (src/losses/hint_loss.h, not the paper's) on a rendered pair whose true
// disparity is known (tests/synthetic_stereo_scene.h): a hint at the truth supervises the pixels
// a wrong prediction explains worse, a hint off the truth does not displace a right prediction,
// and the derivative matches central differences of the value, while the same derivative
// without the mask (every hinted pixel pulled) is caught.

#include "src/losses/hint_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "src/common/gradient_comparison.h"
#include "src/losses/stereo_pyramid.h"
#include "tests/synthetic_stereo_scene.h"

namespace zdepth {
namespace {

constexpr int kWidth = 64, kHeight = 32;
constexpr std::size_t kPlane = static_cast<std::size_t>(kWidth) * kHeight;

struct Fixture {
  testing::StereoScene scene = testing::SlantedPlaneWithBox(kWidth, kHeight, 7);
  StereoPyramid pyramid = BuildStereoPyramid(scene.left, scene.right);
  std::size_t visible = 0;
  Fixture() {
    for (std::uint8_t v : scene.visible) visible += v;
  }
  // (2, H, W): the left view's truth + offset px where the right view sees it (else `elsewhere`),
  // the right view's plane 0 (no hint, and a prediction the right hints never compare with).
  std::vector<float> Left(double offset_px, float elsewhere) const {
    std::vector<float> m(2 * kPlane, 0.0f);
    for (std::size_t k = 0; k < kPlane; ++k)
      m[k] = scene.visible[k] ? static_cast<float>((scene.disparity[k] + offset_px) / kWidth) : elsewhere;
    return m;
  }
};

// A prediction 3 px off the truth against a hint at the truth: at the visible pixels the hint
// reconstructs the views exactly, so it wins nearly everywhere it is given, and
// L_H = w / (2 H W) * (hinted pixels) * 3 / W, each hinted pixel's derivative
// +w scale / (2 H W) (d > h), every other 0.
TEST(HintLoss, AHintAtTheTruthSupervisesAWrongPrediction) {
  const Fixture f;
  const std::vector<float> d = f.Left(3.0, 0.1f), h = f.Left(0.0, 0.0f);
  std::vector<float> grad(2 * kPlane, 0.0f);
  const double w = 2.0, scale = 0.5;
  const HintLossReport r = HintLossForwardBackward(f.pyramid, d.data(), h.data(), StereoLossOptions{}, w, grad.data(),
                                                   scale);
  const double hinted = r.hinted_fraction * 2.0 * kPlane;
  EXPECT_LE(hinted, static_cast<double>(f.visible));
  EXPECT_GT(hinted, 0.9 * static_cast<double>(f.visible));
  EXPECT_NEAR(r.loss, w * r.hinted_fraction * 3.0 / kWidth, 1e-6 * r.loss);
  const float step = static_cast<float>(w * scale / (2.0 * kPlane));
  std::size_t pulled = 0;
  for (float g : grad) {
    EXPECT_TRUE(g == 0.0f || g == step) << g;
    pulled += g == step;
  }
  EXPECT_EQ(static_cast<double>(pulled), hinted);
}

// The converse: the prediction at the truth, the hint 3 px off. The hint explains almost no
// pixel better, so it supervises almost none.
TEST(HintLoss, AHintOffTheTruthLeavesARightPredictionAlone) {
  const Fixture f;
  const std::vector<float> d = f.Left(0.0, 0.1f), h = f.Left(3.0, 0.0f);
  const HintLossReport r = HintLossForwardBackward(f.pyramid, d.data(), h.data(), StereoLossOptions{}, 1.0, nullptr, 1.0);
  EXPECT_LT(r.hinted_fraction * 2.0 * kPlane, 0.1 * static_cast<double>(f.visible));
}

// Unmasked (the supervised control), every pixel with a hint is pulled: the share is the
// hinted pixels', each derivative +-w scale / (2 H W) by the sign of d - h, also where the
// prediction is the truth and the hint is not.
TEST(HintLoss, UnmaskedSupervisesEveryHintedPixel) {
  const Fixture f;
  const std::vector<float> d = f.Left(0.0, 0.1f), h = f.Left(3.0, 0.0f);
  std::vector<float> grad(2 * kPlane, 0.0f);
  const double w = 2.0, scale = 0.5;
  const HintLossReport r = HintLossForwardBackward(f.pyramid, d.data(), h.data(), StereoLossOptions{}, w, grad.data(),
                                                   scale, /*masked=*/false);
  EXPECT_DOUBLE_EQ(r.hinted_fraction * 2.0 * kPlane, static_cast<double>(f.visible));
  EXPECT_NEAR(r.loss, w * r.hinted_fraction * 3.0 / kWidth, 1e-6 * r.loss);
  const float step = static_cast<float>(w * scale / (2.0 * kPlane));
  for (std::size_t k = 0; k < 2 * kPlane; ++k) EXPECT_EQ(grad[k], h[k] > 0.0f ? -step : 0.0f) << k;
}

TEST(HintLoss, NoHintIsNoTermAndABadWeightIsAnError) {
  const Fixture f;
  const std::vector<float> d = f.Left(3.0, 0.1f), none(2 * kPlane, 0.0f);
  std::vector<float> grad(2 * kPlane, 0.0f);
  const HintLossReport r =
      HintLossForwardBackward(f.pyramid, d.data(), none.data(), StereoLossOptions{}, 1.0, grad.data(), 1.0);
  EXPECT_EQ(r.loss, 0.0);
  EXPECT_EQ(r.hinted_fraction, 0.0);
  EXPECT_EQ(grad, none);
  EXPECT_THROW(HintLossForwardBackward(f.pyramid, d.data(), none.data(), StereoLossOptions{}, -1.0, nullptr, 1.0),
               std::invalid_argument);
}

// Central differences of L_H against its derivative where the mask is mixed: the left half of
// the columns predicted at the truth (the hint, 0.5 px off, loses there), the right half 2.5 px
// off (the hint wins), under each appearance loss the trainer offers. The derivative without the
// mask, w sign(d - h) / (2 H W) at every hinted pixel, is the negative control.
// Sampled: every 5th left pixel (the right view has no hint).
TEST(HintLoss, DerivativeMatchesCentralDifferencesAndTheUnmaskedOneIsCaught) {
  const Fixture f;
  std::vector<float> d = f.Left(0.0, 0.1f);
  const std::vector<float> far = f.Left(2.5, 0.1f), h = f.Left(0.5, 0.0f);
  for (std::size_t k = 0; k < kPlane; ++k)
    if (static_cast<int>(k % kWidth) >= kWidth / 2) d[k] = far[k];
  StereoLossOptions l1;
  l1.weights.pm = 0.0;
  StereoLossOptions ssim;
  ssim.appearance = AppearanceLoss::kSsimL1;
  for (const StereoLossOptions& options : {StereoLossOptions{}, l1, ssim}) {
    const double w = 3.0;
    std::vector<float> grad(2 * kPlane, 0.0f);
    const HintLossReport r = HintLossForwardBackward(f.pyramid, d.data(), h.data(), options, w, grad.data(), 1.0);
    ASSERT_GT(r.hinted_fraction, 0.05);
    ASSERT_LT(r.hinted_fraction * 2.0 * kPlane, 0.9 * static_cast<double>(f.visible));
    GradientCheckRow check{"hint", 0, 0, 1e-3, 1e-12}, unmasked{"unmasked", 0, 0, 1e-3, 1e-12};
    const float eps = 2e-5f;  // 0.0013 px: the signs hold (|d - h| >= 0.5 px)
    // The mask is a step of d: where a_v(x; d) crosses a_v(x; h) within +-eps the derivative
    // is undefined, and such a pixel shows as a changed hinted share. They must be rare.
    std::size_t at_a_step = 0, sampled = 0;
    for (std::size_t k = 0; k < kPlane; k += 5, ++sampled) {
      std::vector<float> plus = d, minus = d;
      plus[k] += eps;
      minus[k] -= eps;
      const HintLossReport rp = HintLossForwardBackward(f.pyramid, plus.data(), h.data(), options, w, nullptr, 1.0);
      const HintLossReport rm = HintLossForwardBackward(f.pyramid, minus.data(), h.data(), options, w, nullptr, 1.0);
      if (rp.hinted_fraction != r.hinted_fraction || rm.hinted_fraction != r.hinted_fraction) {
        ++at_a_step;
        continue;
      }
      const double numeric = (rp.loss - rm.loss) / (static_cast<double>(plus[k]) - minus[k]);
      const double wrong = h[k] > 0.0f ? w * (d[k] > h[k] ? 1.0 : -1.0) / (2.0 * kPlane) : 0.0;
      CompareGradients(&grad[k], &numeric, 1, &check);
      CompareGradients(&wrong, &numeric, 1, &unmasked);
    }
    EXPECT_LE(at_a_step, sampled / 100);
    EXPECT_TRUE(check.passed()) << check.max_rel_error;
    EXPECT_FALSE(unmasked.passed()) << unmasked.max_rel_error;
  }
}

}  // namespace
}  // namespace zdepth
