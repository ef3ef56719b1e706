// The gradient buckets of data-parallel training (src/distributed/gradient_buckets.h) in one
// process: the bucket layout, and that DepthNet's and ConfidenceNet's backward report every
// parameter tensor, so every bucket's allreduce starts inside the backward. (The sums
// themselves run under mpirun in tests/distributed_training_test.cpp.)

#include "src/distributed/gradient_buckets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "src/nn/confidence_net.h"
#include "src/nn/depth_net.h"

namespace zdepth {
namespace {

using dist::GradientBuckets;

void ExpectContiguousCover(const GradientBuckets& buckets, const nn::ParameterSet<float>& params, std::size_t bytes) {
  std::size_t end = params.size();
  for (const GradientBuckets::Bucket& b : buckets.buckets()) {
    EXPECT_EQ(b.offset + b.count, end) << "buckets go from the last tensor to the first, adjacent";
    EXPECT_TRUE(b.count * sizeof(float) <= bytes || b.tensors == 1) << "only a single large tensor exceeds the size";
    end = b.offset;
  }
  EXPECT_EQ(end, 0u);
}

// net: after Forward, with its output gradient written.
// bytes: an eighth of the net's parameters, so there are several buckets.
template <typename Net>
void ExpectEveryBucketStartsInTheBackward(Net& net) {
  const std::size_t bytes = net.parameters().size() * sizeof(float) / 8;
  GradientBuckets buckets(&dist::Communicator::World(), &net.parameters(), bytes);
  ExpectContiguousCover(buckets, net.parameters(), bytes);
  EXPECT_GT(buckets.buckets().size(), 3u);
  buckets.Begin();
  EXPECT_EQ(buckets.started_during_backward(), 0);
  net.parameters().ZeroGradients();
  net.Backward();
  EXPECT_EQ(buckets.started_during_backward(), static_cast<int>(buckets.buckets().size()))
      << "a layer's backward did not report its tensors";
  // One process: the mean over one rank is the gradient itself.
  const std::vector<float> before(net.parameters().gradients(), net.parameters().gradients() + net.parameters().size());
  buckets.Finish();
  EXPECT_TRUE(std::equal(before.begin(), before.end(), net.parameters().gradients()));
}

TEST(GradientBuckets, DepthNetsBackwardStartsEveryBucket) {
  nn::DepthNet<float> net(nn::DepthNetConfig::Tiny());
  net.parameters().InitGlorot(1);
  const int n = 1, h = 128, w = 128;
  std::vector<float> image(3 * h * w);
  std::mt19937 rng(2);
  for (float& v : image) v = std::uniform_real_distribution<float>(0, 1)(rng);
  net.Forward(image.data(), n, h, w);
  for (int s = 0; s < nn::kDisparityScales; ++s)
    for (std::size_t i = 0; i < net.disparity_gradient(s).count(); ++i) net.disparity_gradient(s).data()[i] = 1e-3f;
  ExpectEveryBucketStartsInTheBackward(net);
}

TEST(GradientBuckets, ConfidenceNetsBackwardStartsEveryBucket) {
  nn::ConfidenceNet<float> net(nn::ConfidenceNetConfig::Tiny());
  net.parameters().InitGlorot(1);
  const int n = 1, h = 128, w = 128;
  std::vector<float> image(3 * h * w, 0.5f);
  net.Forward(image.data(), n, h, w);
  for (std::size_t i = 0; i < net.confidence_gradient().count(); ++i) net.confidence_gradient().data()[i] = 1e-3f;
  ExpectEveryBucketStartsInTheBackward(net);
}

TEST(GradientBuckets, ABucketStartsOnlyWhenAllItsTensorsAreReported) {
  nn::ParameterSet<float> params;
  params.Add("a", {100}, 10, 10);   // 400 B
  params.Add("b", {100}, 10, 10);   // 400 B
  params.Add("c", {300}, 10, 10);   // 1200 B: a bucket of its own
  params.Allocate();
  GradientBuckets buckets(&dist::Communicator::World(), &params, 1000);
  ASSERT_EQ(buckets.buckets().size(), 2u);
  EXPECT_EQ(buckets.buckets()[0].tensors, 1);  // c, the last registered, first
  EXPECT_EQ(buckets.buckets()[1].tensors, 2);  // b and a
  buckets.Begin();
  params.GradientReady(1);
  EXPECT_EQ(buckets.started_during_backward(), 0);
  params.GradientReady(1);  // a second report of b does not count as a
  EXPECT_EQ(buckets.started_during_backward(), 0);
  params.GradientReady(0);
  EXPECT_EQ(buckets.started_during_backward(), 1);
  buckets.Finish();  // c was never reported: Finish starts it
  EXPECT_TRUE(buckets.buckets()[0].started);
  buckets.Begin();
  EXPECT_FALSE(buckets.buckets()[1].started);
}

}  // namespace
}  // namespace zdepth
