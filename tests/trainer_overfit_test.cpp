// The full training step (DepthNet + ConfidenceNet + all losses + Adam) on one fixed pair, an
// Aloe crop (data/middlebury/aloe) resized to 256 x 128: the total loss must fall by half
// within 300 steps, and steps are bit-for-bit repeatable for a seed and thread count.
//
// Under AddressSanitizer the paper-size nets would take too long for CI, so that build
// trains a net with a quarter of the channels (same layers, skips and heads), stops as soon
// as the loss has halved and still has to get there within 300 steps.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "src/image/pyramid.h"
#include "src/io/stereo_pair.h"
#include "src/trainer/trainer.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// The middle band of the 1282 x 1110 views with the 2:1 aspect of the input, area-resized.
Image AloeCrop(const std::string& file) {
  const Image full = LoadImageFile(testing::SourcePath("data/middlebury/aloe/" + file), "Aloe view");
  const int w = full.width, h = w / 2, y0 = (full.height - h) / 2;
  Image band(w, h, full.channels);
  for (int c = 0; c < full.channels; ++c)
    for (int y = 0; y < h; ++y) std::copy(full.row(c, y0 + y), full.row(c, y0 + y) + w, band.row(c, y));
  return ResizeArea(band, 256, 128);
}

TrainerOptions OverfitOptions() {
  TrainerOptions o;
  o.seed = 3;
  o.total_steps = 300;
  if (kSanitized) {
    for (auto& c : o.depth.encoder_channels) c /= 4;
    for (auto& c : o.depth.decoder_channels) c /= 4;
    for (auto& c : o.confidence.encoder_channels) c /= 4;
    for (auto& c : o.confidence.decoder_channels) c /= 4;
  }
  return o;
}

StereoBatch AloeBatch() {
  static const Image left = AloeCrop("aloeL.jpg"), right = AloeCrop("aloeR.jpg");
  StereoBatch batch;
  batch.Set({&left}, {&right});
  return batch;
}

TEST(TrainerOverfit, TheTotalLossHalvesWithin300StepsOnOneAloePair) {
  const StereoBatch batch = AloeBatch();
  Trainer trainer(OverfitOptions());
  // Each step reports the loss of the weights it starts from: step 1 the initial loss,
  // step k + 1 the loss after k updates.
  double initial = 0.0;
  int halved_at = 0;  // updates after which the loss was first at most half the initial one
  int steps = 0;
  for (int step = 1; step <= 300 && !(kSanitized && halved_at > 0); ++step, ++steps) {
    const StepReport r = trainer.Step(batch);
    if (step == 1) initial = r.depth.total;
    if (halved_at == 0 && r.depth.total <= 0.5 * initial) halved_at = step - 1;
    if (step % 50 == 0 || step == 1)
      std::printf("step %3d  total %.5f  pm %.5f vr %.5f ds %.5f dc %.5f  conf %.5f  lr %.1e\n", step, r.depth.total,
                  r.depth.pm, r.depth.vr, r.depth.ds, r.depth.dc, r.confidence, r.learning_rate);
  }
  const double final_loss = trainer.Evaluate(batch).depth.total;
  std::printf("initial %.5f  after %d steps %.5f (%.1f%% of the initial); halved after %d steps%s\n", initial, steps,
              final_loss, 100.0 * final_loss / initial, halved_at,
              kSanitized ? "  [quarter-channel net, sanitizer build]" : "");
  EXPECT_GT(halved_at, 0) << "the loss did not halve within 300 steps";
  EXPECT_LE(final_loss, 0.5 * initial);
}

TEST(TrainerOverfit, StepsAreRepeatableForASeed) {
  const StereoBatch batch = AloeBatch();
  auto run = [&](std::vector<double>* losses, std::vector<float>* weights) {
    Trainer trainer(OverfitOptions());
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
