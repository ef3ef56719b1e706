// The scaling model's formulas (src/distributed/scaling_model.h) on numbers worked by hand.

#include "src/distributed/scaling_model.h"

#include <gtest/gtest.h>

namespace zdepth::dist {
namespace {

TEST(ScalingModel, RingAllreduceOfAMillionFloatsOnFourRanks) {
  // 2 x 3 / 4 x 4 B x 1e6 = 6e6 B per rank.
  EXPECT_DOUBLE_EQ(RingAllreduceBytes(1e6, 4), 6e6);
  EXPECT_DOUBLE_EQ(RingAllreduceBytes(1e6, 1), 0.0);  // nothing to send alone
  // 10 Gb/s = 1.25e9 B/s: 4.8 ms, plus 6 messages x 5 us.
  EXPECT_NEAR(AllreduceSeconds(1e6, 4, 10.0, 5e-6), 4.8e-3 + 30e-6, 1e-12);
  // Large N: the bytes approach 8 B per parameter.
  EXPECT_NEAR(RingAllreduceBytes(1e6, 1000), 8e6 * 999.0 / 1000.0, 1e-6);
}

TEST(ScalingModel, OverlapHidesCommunicationUpToTheBackwardButNotTheLastBucket) {
  // 1 s of compute, 60 % backward, 4 buckets.
  EXPECT_DOUBLE_EQ(ExposedSeconds(0.4, 1.0, 0.6, 4, true), 0.1);   // all but the last quarter hidden
  EXPECT_DOUBLE_EQ(ExposedSeconds(1.0, 1.0, 0.6, 4, true), 0.4);   // more than the backward can hide
  EXPECT_DOUBLE_EQ(ExposedSeconds(0.4, 1.0, 0.6, 4, false), 0.4);  // no overlap: all of it
  EXPECT_DOUBLE_EQ(Efficiency(1.0, 0.25), 0.8);
  EXPECT_THROW(ExposedSeconds(0.4, 1.0, 0.6, 0, true), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth::dist
