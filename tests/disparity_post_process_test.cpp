// monodepth's post-processing (src/inference/disparity_post_process.h) on hand-made planes:
// the ramp a(x) = 1 - clip(20 (x / (W - 1) - 0.05), 0, 1) is 1 up to u = 0.05 and 0 from
// u = 0.1, so on a 201-pixel row (u = x / 200) columns 0..10 take the mirrored prediction,
// columns 190..200 the direct one, columns 20..180 the mean, and column 15 (a = 0.5, b = 0)
// the average of the mirrored value and the mean.

#include "src/inference/disparity_post_process.h"

#include <gtest/gtest.h>

#include <vector>

namespace zdepth {
namespace {

TEST(PostProcessDisparity, BlendsAsMonodepthDoes) {
  const int w = 201, h = 2;
  std::vector<float> direct(w * h), flipped(w * h), out(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      direct[y * w + x] = 0.1f + 0.001f * x + 0.01f * y;
      flipped[y * w + x] = 0.2f - 0.0005f * x;  // its mirror at x is 0.2 - 0.0005 (200 - x)
    }
  PostProcessDisparity(direct.data(), flipped.data(), h, w, out.data());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double d = direct[y * w + x], m = 0.2 - 0.0005 * (200 - x), mean = 0.5 * (d + m);
      double expected = mean;
      if (x <= 10) expected = m;
      else if (x >= 190) expected = d;
      else if (x == 15) expected = 0.5 * m + 0.5 * mean;
      else if (x >= 20 && x <= 180) expected = mean;
      else continue;  // inside a ramp, not hand-derived
      EXPECT_NEAR(out[y * w + x], expected, 1e-6) << x << " " << y;
    }
}

TEST(PostProcessDisparity, AgreeingPredictionsAreKept) {
  const int w = 64, h = 3;
  std::vector<float> d(w * h), f(w * h), out(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      d[y * w + x] = 0.05f + 0.002f * x * (y + 1);
      f[y * w + (w - 1 - x)] = d[y * w + x];  // the mirrored image predicts the mirrored map
    }
  PostProcessDisparity(d.data(), f.data(), h, w, out.data());
  for (int i = 0; i < w * h; ++i) EXPECT_NEAR(out[i], d[i], 1e-7);
}

}  // namespace
}  // namespace zdepth
