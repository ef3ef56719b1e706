// The stereo confidence of the study (src/inference/patch_matching_confidence.h): 1 - L_PM
// of Eq. 3-4 per left pixel. On a pair whose right view is the left view shifted by k
// pixels, the true disparity matches every interior patch exactly, so ZNCC is 1 up to the
// regularisation and the confidence is ~1; a wrong disparity on white-noise texture
// correlates patches of independent pixels, ZNCC ~ 0, confidence ~ 1/2.

#include "src/inference/patch_matching_confidence.h"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace zdepth {
namespace {

constexpr int kW = 96, kH = 40, kShift = 6, kPatch = 5;

// Left: white noise per pixel (all channels alike); right(x) = left(x + kShift), so that
// I_r(x - kShift) = I_l(x) (Eq. 3 samples the right view at x - d_l).
void ShiftedNoisePair(Image* left, Image* right) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  *left = Image(kW, kH, 3);
  *right = Image(kW, kH, 3);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const float v = u(rng);
      for (int c = 0; c < 3; ++c) left->at(c, y, x) = v;
    }
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) right->at(c, y, x) = left->at(c, y, std::min(x + kShift, kW - 1));
}

// Mean over the pixels whose patches read only valid samples at the true shift.
double InteriorMean(const Image& confidence) {
  const int r = kPatch / 2;
  double sum = 0.0;
  int n = 0;
  for (int y = r; y < kH - r; ++y)
    for (int x = kShift + r; x < kW - r - kShift; ++x) {
      sum += confidence.at(0, y, x);
      ++n;
    }
  return sum / n;
}

TEST(PatchMatchingConfidence, TrueDisparityIsConfidentAWrongOneIsChance) {
  Image left, right;
  ShiftedNoisePair(&left, &right);
  const Image truth(kW, kH, 1, static_cast<float>(kShift) / kW);  // width fraction
  const Image zero(kW, kH, 1, 0.0f);
  const Image mirrored(kW, kH, 1, -static_cast<float>(kShift) / kW);  // the opposite direction
  const Image at_truth = PatchMatchingConfidence(left, right, truth, kPatch, 1e-4);
  EXPECT_GT(InteriorMean(at_truth), 0.99);
  for (const Image* wrong : {&zero, &mirrored}) {
    const double chance = InteriorMean(PatchMatchingConfidence(left, right, *wrong, kPatch, 1e-4));
    EXPECT_GT(chance, 0.4);
    EXPECT_LT(chance, 0.6);
  }
  for (float v : at_truth.data) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LT(v, 1.0f);
  }
}

TEST(PatchMatchingConfidence, RejectsMismatchedSizes) {
  Image left, right;
  ShiftedNoisePair(&left, &right);
  EXPECT_THROW(PatchMatchingConfidence(left, Image(kW - 1, kH, 3), Image(kW, kH, 1), kPatch, 1e-4),
               std::invalid_argument);
  EXPECT_THROW(PatchMatchingConfidence(left, right, Image(kW, kH / 2, 1), kPatch, 1e-4), std::invalid_argument);
  EXPECT_THROW(PatchMatchingConfidence(left, right, Image(kW, kH, 1), 4, 1e-4), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
