#include "src/image/horizontal_sampler.h"

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <vector>

namespace zdepth {
namespace {

using Jet1 = ceres::Jet<double, 1>;

const std::vector<float> kRow = {0.2f, 0.9f, 0.4f, 0.4f, 1.0f, 0.0f};

TEST(HorizontalSampler, ReproducesPixelsAtIntegerPositions) {
  for (int x = 0; x < static_cast<int>(kRow.size()); ++x) {
    EXPECT_DOUBLE_EQ(SampleRow(kRow.data(), 6, static_cast<double>(x)), kRow[x]) << x;
  }
}

TEST(HorizontalSampler, LinearBetweenNeighbours) {
  for (int x = 0; x + 1 < 6; ++x) {
    for (double t : {0.1, 0.25, 0.5, 0.8}) {
      const double expected = (1.0 - t) * kRow[x] + t * kRow[x + 1];
      EXPECT_NEAR(SampleRow(kRow.data(), 6, x + t), expected, 1e-7) << x << " " << t;
    }
  }
}

TEST(HorizontalSampler, ClampsToEdgePixelOutsideTheRow) {
  EXPECT_DOUBLE_EQ(SampleRow(kRow.data(), 6, -0.3), kRow[0]);
  EXPECT_DOUBLE_EQ(SampleRow(kRow.data(), 6, -7.0), kRow[0]);
  EXPECT_DOUBLE_EQ(SampleRow(kRow.data(), 6, 5.2), kRow[5]);
  EXPECT_DOUBLE_EQ(SampleRow(kRow.data(), 6, 40.0), kRow[5]);
}

TEST(HorizontalSampler, JetDerivativeIsTheSegmentSlopeAndZeroWhenClamped) {
  for (double x : {0.3, 1.7, 2.5, 3.01, 4.99}) {
    const Jet1 s = SampleRow(kRow.data(), 6, Jet1(x, 0));
    const int i0 = static_cast<int>(x);
    EXPECT_NEAR(s.v[0], kRow[i0 + 1] - kRow[i0], 1e-7) << x;
    const SampleTaps taps = TapsAt(x, 6);
    EXPECT_NEAR(SampleSlope(kRow.data(), taps), s.v[0], 1e-12) << x;
    EXPECT_NEAR(taps.w0 * kRow[taps.i0] + taps.w1 * kRow[taps.i1], s.a, 1e-7) << x;
  }
  for (double x : {-0.5, 5.5}) {
    EXPECT_EQ(SampleRow(kRow.data(), 6, Jet1(x, 0)).v[0], 0.0) << x;
    EXPECT_EQ(SampleSlope(kRow.data(), TapsAt(x, 6)), 0.0) << x;
  }
}

TEST(HorizontalSampler, SamplesAllChannelRowsOfAnImage) {
  Image image(3, 2, 2);
  for (int c = 0; c < 2; ++c)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x) image.at(c, y, x) = static_cast<float>(100 * c + 10 * y + x);
  EXPECT_NEAR(Sample(image, 1, 1.5, 1), 111.5, 1e-9);
  EXPECT_NEAR(Sample(image, 0, 0.25, 0), 0.25, 1e-9);
}

}  // namespace
}  // namespace zdepth
