// The trainer learns every term: DepthNet + ConfidenceNet + the paper's loss + Adam on a
// pair rendered from a known scene (tests/synthetic_stereo_scene.h: slanted plane and an
// occluding box), so the predicted disparity can be scored against the true one.
//
// After training, each of these must hold (the thresholds are set well inside what the
// honest run reaches and are stated in the test names' comments):
//   L_PM, L_VR fall to at most kPmVrFraction (60 %) of their initial values;
//   L_conf falls to at most kConfFraction of its initial value;
//   L_DS and L_DC stay at most kRegulariserFactor times those of the true disparity
//   fields (a flipped smoothness or consistency gradient makes the fields rough or the
//   two views disagree: both terms then exceed the true fields' by far);
//   the end-point error of the full-scale left disparity on the pixels the right view
//   sees at least halves from the initial network's.
// Each term's backward with its sign flipped (StereoLossOptions::flipped_backward,
// TrainerOptions::flipped_confidence_backward) must break at least one of them: those
// runs are tests that expect the criteria to fail, so a trainer with a broken gradient in
// any term cannot pass.
//
// Net: the paper's layers with 1/8 of the channels; Adam at 1e-3, 300 steps, batch 1.
// The sanitizer build trains on a 128 x 128 pair (the same scene, scaled) and checks the
// same criteria.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "src/losses/stereo_loss.h"
#include "src/trainer/trainer.h"
#include "tests/synthetic_stereo_scene.h"

namespace zdepth {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

constexpr int kWidth = kSanitized ? 128 : 256, kHeight = 128;
constexpr int kSteps = 300;
// 0.6: the right trainer reaches 47 % (L_PM) and 50-54 % (L_VR) at both sizes; with L_VR's
// gradient flipped, L_PM still pulls the disparity and L_VR ends at 65-67 %.
constexpr double kPmVrFraction = 0.6, kConfFraction = 0.7, kRegulariserFactor = 3.0;
// w_d raised from the paper's 0.1: in width units the smoothness gradient is so small that
// 300 steps could not tell a flipped one from a right one (measured: L_DS 0.0058 flipped
// vs 0.0049 right at w_d = 0.1; 0.033 vs 0.0039 at w_d = 1). The other weights are the paper's.
constexpr double kSmoothnessWeight = 1.0;

struct Outcome {
  double initial_pm = 0, initial_vr = 0, initial_conf = 0, initial_epe = 0;
  double pm = 0, vr = 0, conf = 0, ds = 0, dc = 0, epe = 0;
  double true_ds = 0, true_dc = 0;  // of the true fields, both views
  std::vector<std::string> failed;   // the criteria that do not hold
};

const testing::StereoScene& Scene() {
  static const testing::StereoScene scene = testing::SlantedPlaneWithBox(kWidth, kHeight, 7);
  return scene;
}

StereoBatch SceneBatch() {
  StereoBatch batch;
  batch.Set({&Scene().left}, {&Scene().right});
  return batch;
}

// Mean |d - d*| over the visible pixels, px at full scale.
double EndPointError(Trainer& trainer) {
  const nn::Tensor<float>& d = trainer.depth_net().disparity(0);  // (1, 2, H, W), fractions
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < Scene().disparity.size(); ++k) {
    if (!Scene().visible[k]) continue;
    sum += std::abs(static_cast<double>(d.data()[k]) * kWidth - Scene().disparity[k]);
    ++count;
  }
  return sum / count;
}

// L_DS and L_DC of the true fields at every scale: left from the scene, right from the
// left by forward warping (nearest pixel, larger disparity wins), area-downsampled.
LossTerms TrueFieldTerms(const StereoBatch& batch) {
  const int w = kWidth, h = kHeight;
  std::vector<double> left(Scene().disparity), right(left.size(), 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double d = left[y * w + x];
      const int xr = static_cast<int>(std::lround(x - d));
      if (xr >= 0 && xr < w) right[y * w + xr] = std::max(right[y * w + xr], d);
    }
  for (int y = 0; y < h; ++y)  // right-view pixels nobody maps to (the box's shadow): the row's background
    for (int x = 0; x < w; ++x)
      if (right[y * w + x] == 0.0) right[y * w + x] = left[y * w + (w - 1)];
  std::array<std::vector<double>, kPyramidLevels> fields, grads;
  for (int s = 0; s < kPyramidLevels; ++s) {
    const int ws = w >> s, hs = h >> s, f = 1 << s;
    fields[s].assign(2 * ws * hs, 0.0);
    grads[s].assign(2 * ws * hs, 0.0);
    for (int v = 0; v < 2; ++v)
      for (int y = 0; y < hs; ++y)
        for (int x = 0; x < ws; ++x) {
          double sum = 0.0;
          for (int dy = 0; dy < f; ++dy)
            for (int dx = 0; dx < f; ++dx) sum += (v == 0 ? left : right)[(y * f + dy) * w + x * f + dx];
          fields[s][v * ws * hs + y * ws + x] = sum / (f * f) / w;  // fraction of the width
        }
  }
  return StereoLossForwardBackward<double>(batch.pyramids[0],
                                           {fields[0].data(), fields[1].data(), fields[2].data(), fields[3].data()},
                                           {nullptr, nullptr, nullptr, nullptr}, 1.0, StereoLossOptions{});
}

TrainerOptions LearningOptions() {
  TrainerOptions o;
  o.seed = 5;
  o.learning_rate = 1e-3;
  o.total_steps = kSteps;
  o.loss.weights.ds = kSmoothnessWeight;
  for (auto& c : o.depth.encoder_channels) c /= 8;
  for (auto& c : o.depth.decoder_channels) c = std::max(2, c / 8);
  for (auto& c : o.confidence.encoder_channels) c /= 8;
  for (auto& c : o.confidence.decoder_channels) c = std::max(2, c / 8);
  return o;
}

Outcome Train(LossTerm flipped, bool flip_confidence) {
  TrainerOptions o = LearningOptions();
  o.loss.flipped_backward = flipped;
  o.flipped_confidence_backward = flip_confidence;
  Trainer trainer(o);
  const StereoBatch batch = SceneBatch();

  Outcome out;
  const StepReport initial = trainer.Evaluate(batch);
  out.initial_pm = initial.depth.pm;
  out.initial_vr = initial.depth.vr;
  out.initial_conf = initial.confidence;
  out.initial_epe = EndPointError(trainer);
  for (int step = 1; step <= kSteps; ++step) {
    const StepReport r = trainer.Step(batch);
    if (step % 100 == 0 || step == 1)
      std::printf("  step %3d  total %.5f  pm %.5f vr %.5f ds %.6f dc %.6f  conf %.5f\n", step, r.depth.total,
                  r.depth.pm, r.depth.vr, r.depth.ds, r.depth.dc, r.confidence);
  }
  const StepReport final_report = trainer.Evaluate(batch);
  out.pm = final_report.depth.pm;
  out.vr = final_report.depth.vr;
  out.ds = final_report.depth.ds;
  out.dc = final_report.depth.dc;
  out.conf = final_report.confidence;
  out.epe = EndPointError(trainer);
  const LossTerms truth = TrueFieldTerms(batch);
  out.true_ds = truth.ds;
  out.true_dc = truth.dc;

  if (!(out.pm <= kPmVrFraction * out.initial_pm)) out.failed.push_back("L_PM");
  if (!(out.vr <= kPmVrFraction * out.initial_vr)) out.failed.push_back("L_VR");
  if (!(out.conf <= kConfFraction * out.initial_conf)) out.failed.push_back("L_conf");
  if (!(out.ds <= kRegulariserFactor * out.true_ds)) out.failed.push_back("L_DS");
  if (!(out.dc <= kRegulariserFactor * out.true_dc)) out.failed.push_back("L_DC");
  if (!(out.epe <= 0.5 * out.initial_epe)) out.failed.push_back("EPE");
  std::printf("flipped %s%s: pm %.4f -> %.4f, vr %.4f -> %.4f, conf %.4f -> %.4f, ds %.6f (true %.6f), "
              "dc %.6f (true %.6f), EPE %.2f -> %.2f px; failed:",
              LossTermName(flipped).c_str(), flip_confidence ? "+conf" : "", out.initial_pm, out.pm, out.initial_vr,
              out.vr, out.initial_conf, out.conf, out.ds, out.true_ds, out.dc, out.true_dc, out.initial_epe, out.epe);
  for (const std::string& f : out.failed) std::printf(" %s", f.c_str());
  std::printf("%s\n", out.failed.empty() ? " none" : "");
  return out;
}

TEST(TrainerLearning, EveryTermLearnsAndTheDisparityErrorHalves) {
  const Outcome out = Train(LossTerm::kNone, false);
  EXPECT_TRUE(out.failed.empty()) << "criteria not met: " << ::testing::PrintToString(out.failed);
}

// The negative controls: each wrong gradient must be caught by the criteria above.
class TrainerLearningWithAWrongGradient : public ::testing::TestWithParam<LossTerm> {};

TEST_P(TrainerLearningWithAWrongGradient, FailsTheCriteria) {
  const Outcome out = Train(GetParam(), false);
  EXPECT_FALSE(out.failed.empty()) << "a flipped " << LossTermName(GetParam()) << " gradient went unnoticed";
}

INSTANTIATE_TEST_SUITE_P(EachTerm, TrainerLearningWithAWrongGradient,
                         ::testing::Values(LossTerm::kPatchMatching, LossTerm::kViewReconstruction,
                                           LossTerm::kSmoothness, LossTerm::kConsistency),
                         [](const ::testing::TestParamInfo<LossTerm>& info) { return LossTermName(info.param); });

TEST(TrainerLearningWithAWrongGradient, FlippedConfidenceFailsTheCriteria) {
  const Outcome out = Train(LossTerm::kNone, true);
  EXPECT_FALSE(out.failed.empty()) << "a flipped confidence gradient went unnoticed";
}

TEST(TrainerLearning, StepsAreRepeatableForASeed) {
  const StereoBatch batch = SceneBatch();
  auto run = [&](std::vector<double>* losses, std::vector<float>* weights) {
    Trainer trainer(LearningOptions());
    for (int step = 0; step < 3; ++step) losses->push_back(trainer.Step(batch).depth.total);
    const auto& p = trainer.depth_net().parameters();
    weights->assign(p.values(), p.values() + p.size());
  };
  std::vector<double> la, lb;
  std::vector<float> wa, wb;
  run(&la, &wa);
  run(&lb, &wb);
  EXPECT_EQ(la, lb);
  EXPECT_TRUE(wa == wb);
  EXPECT_NE(la.front(), la.back());  // the steps did change the weights
}

}  // namespace
}  // namespace zdepth
