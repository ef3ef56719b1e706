// The one definition of the paper's total loss (src/losses/paper_loss.h) and its three
// users: L_DS and L_DC in width units at every scale (values derived by hand on fields
// whose per-pixel terms are known), and the trainer's fused loss, the Ceres reference and
// the per-image optimiser's energy giving the same terms on the same fields.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "src/gradcheck/ceres_loss_reference.h"
#include "src/losses/paper_loss.h"
#include "src/losses/stereo_loss.h"
#include "src/losses/stereo_pyramid.h"
#include "src/optimize/disparity_fields.h"
#include "src/optimize/paper_energy.h"
#include "src/optimize/stereo_levels.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

constexpr int kW = 128, kH = 64;

struct Fields {  // [scale] (2, H_s, W_s) width fractions
  std::array<std::vector<double>, kLossScales> value, grad;
  std::array<const double*, kLossScales> values() const {
    return {value[0].data(), value[1].data(), value[2].data(), value[3].data()};
  }
  std::array<double*, kLossScales> grads() { return {grad[0].data(), grad[1].data(), grad[2].data(), grad[3].data()}; }
};

// Left: a ramp d_l(x) = slope * x / W_s (fractions, so p_l(x) = slope * x pixels); right:
// the constant `right`.
Fields RampAndConstant(const StereoPyramid& p, double slope, double right) {
  Fields f;
  for (int s = 0; s < kLossScales; ++s) {
    const int w = p.width(s), h = p.height(s);
    f.value[s].assign(2 * w * h, right);
    f.grad[s].assign(2 * w * h, 0.0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) f.value[s][y * w + x] = slope * x / w;
  }
  return f;
}

Image Flat(int w, int h) {
  Image image(w, h, 3);
  for (float& v : image.data) v = 0.5f;
  return image;
}

TEST(PaperLossDefinition, PaperValues) {
  const StereoLossOptions o;
  EXPECT_EQ(o.weights.pm, 0.5);
  EXPECT_EQ(o.weights.vr, 1.0);
  EXPECT_EQ(o.weights.ds, 0.1);
  EXPECT_EQ(o.weights.dc, 1.0);
  EXPECT_EQ(o.patch_sizes, (std::array<int, 4>{5, 5, 7, 9}));
  EXPECT_EQ(kScaleViewMean, 1.0 / 8.0);
  EXPECT_EQ(TermUnitFactor(LossTerm::kPatchMatching, 512), 1.0);
  EXPECT_EQ(TermUnitFactor(LossTerm::kViewReconstruction, 512), 1.0);
  EXPECT_EQ(TermUnitFactor(LossTerm::kSmoothness, 512), 1.0 / 512);
  EXPECT_EQ(TermUnitFactor(LossTerm::kConsistency, 64), 1.0 / 64);
}

// Flat views: every edge weight is exp(0) = 1. The left ramp's forward x-differences are
// slope / W_s in width units at each of the W_s - 1 columns that have a right neighbour
// and there are no y-differences, so L_DS^{s,left} = (slope / W_s) (W_s - 1) / W_s; the
// constant right view has L_DS = 0. In pixels it would be slope (W_s - 1) / W_s.
TEST(PaperLossDefinition, SmoothnessIsInWidthUnitsAtEveryScale) {
  const StereoPyramid p = BuildStereoPyramid(Flat(kW, kH), Flat(kW, kH));
  const double slope = 0.6;
  Fields f = RampAndConstant(p, slope, 0.0);
  const LossTerms t = StereoLossForwardBackward<double>(p, f.values(), f.grads(), 1.0, StereoLossOptions{});
  double expected_mean = 0.0;
  for (int s = 0; s < kLossScales; ++s) {
    const double w = kW >> s;
    const double left = slope / w * (w - 1) / w;
    EXPECT_NEAR(t.per_scale[s].ds, left / 2, 1e-12) << "scale " << s;
    expected_mean += left / 8;
  }
  EXPECT_NEAR(t.ds, expected_mean, 1e-12);
}

// Constant fields d_l = a, d_r = b: every sample of the other view reads b (or a), so
// l_DC = |a - b| at every pixel of both views in width units, at every scale; in pixels
// it would be W_s |a - b|.
TEST(PaperLossDefinition, ConsistencyIsInWidthUnitsAtEveryScale) {
  const StereoPyramid p = BuildStereoPyramid(Flat(kW, kH), Flat(kW, kH));
  const double a = 0.05, b = 0.02;
  Fields f = RampAndConstant(p, 0.0, b);
  for (int s = 0; s < kLossScales; ++s) {
    const std::size_t plane = p.left[s].plane_size();
    std::fill(f.value[s].begin(), f.value[s].begin() + plane, a);
  }
  const LossTerms t = StereoLossForwardBackward<double>(p, f.values(), f.grads(), 1.0, StereoLossOptions{});
  for (int s = 0; s < kLossScales; ++s) EXPECT_NEAR(t.per_scale[s].dc, a - b, 1e-12) << "scale " << s;
  EXPECT_NEAR(t.dc, a - b, 1e-12);
  EXPECT_NEAR(t.total, 0.5 * t.pm + t.vr + 0.1 * t.ds + (a - b), 1e-12);
}

// The three users of the definition on one textured pair with non-trivial fields: the
// trainer's fused loss, the Ceres reference and, scale by scale, the optimiser's energy.
TEST(PaperLossDefinition, TrainerReferenceAndOptimiserAgree) {
  const Image left = testing::TexturedImage(kW, kH, 3, 5);
  const Image right = testing::ShiftLeftByDisparity(left, 6);
  const StereoPyramid p = BuildStereoPyramid(left, right);
  Fields f = RampAndConstant(p, 0.07, 5.0 / kW);
  for (int s = 0; s < kLossScales; ++s)
    for (std::size_t k = 0; k < f.value[s].size(); ++k) f.value[s][k] += 0.01 * std::sin(0.37 * k);
  const StereoLossOptions o;
  const LossTerms trainer = StereoLossForwardBackward<double>(p, f.values(), f.grads(), 1.0, o);
  Fields g = f;
  for (auto& v : g.grad) std::fill(v.begin(), v.end(), 0.0);
  const LossTerms reference = StereoLossReference(p, f.values(), o, g.grads());
  EXPECT_NEAR(trainer.total, reference.total, 1e-12);
  for (int s = 0; s < kLossScales; ++s) {
    EXPECT_NEAR(trainer.per_scale[s].ds, reference.per_scale[s].ds, 1e-13);
    EXPECT_NEAR(trainer.per_scale[s].dc, reference.per_scale[s].dc, 1e-13);
  }

  const std::vector<StereoLevel> levels = BuildStereoLevels(left, right, kLossScales);
  for (int s = 0; s < kLossScales; ++s) {
    const int w = p.width(s), h = p.height(s);
    DisparityFields fields(w, h);
    for (int k = 0; k < w * h; ++k) {
      fields.left[k] = f.value[s][k] * w;  // the optimiser's fields are pixels
      fields.right[k] = f.value[s][w * h + k] * w;
    }
    const PaperEnergy energy(levels[s], o.patch_sizes[s], o.weights, SurrogateOptions{}, DisparityUnit::kWidth,
                             fields);
    const PaperObjective level = energy.Objective(FlattenFields(fields).data());
    const ScaleLossTerms& expected = trainer.per_scale[s];
    EXPECT_NEAR(level.term[kPatchTerm], expected.pm, 1e-9) << "scale " << s;
    EXPECT_NEAR(level.term[kReconstructionTerm], expected.vr, 1e-9) << "scale " << s;
    EXPECT_NEAR(level.term[kSmoothnessTerm], expected.ds, 1e-9) << "scale " << s;
    EXPECT_NEAR(level.term[kConsistencyTerm], expected.dc, 1e-9) << "scale " << s;
  }
}

}  // namespace
}  // namespace zdepth
