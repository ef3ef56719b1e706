// Speed of the trainer's stereo losses (src/losses/) in the training configuration: a
// batch of 4 pairs at 512x256 (and 256x128), all 4 scales, both views, every term,
// forward + analytic backward in float, as the trainer calls them per batch item; with
// the paper's appearance loss and with ssim_l1 (Godard et al.'s SSIM + L1).
//
//   build/benchmarks/stereo_loss_benchmark [--benchmark_filter=...]
//
// Counters: items/s (pairs per second). The pyramid (area resampling, grey, edge
// weights) is built once per pair per step and timed separately. Thread count:
// OMP_NUM_THREADS (default: all cores).

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "src/losses/stereo_loss.h"
#include "src/losses/stereo_pyramid.h"

namespace zdepth {
namespace {

constexpr int kBatch = 4;

// Smooth random texture plus noise, [0, 1], 3 channels; the right view a shifted copy.
Image TexturedPair(int width, int height, unsigned seed, int shift, Image* right) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Image left(width, height, 3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        left.at(c, y, x) = static_cast<float>(
            0.5 + 0.3 * std::sin(0.11 * x + 0.07 * y + c) * std::cos(0.05 * x - 0.13 * y) + 0.1 * (u(rng) - 0.5));
  *right = Image(width, height, 3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) right->at(c, y, x) = left.at(c, y, std::min(x + shift, width - 1));
  return left;
}

struct Batch {
  std::vector<Image> left, right;
  std::vector<StereoPyramid> pyramids;
  // [item][scale] (2, H_s, W_s) fractions and gradients
  std::vector<std::array<std::vector<float>, kPyramidLevels>> disparity, grad;
};

Batch MakeBatch(int width, int height) {
  Batch b;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < kBatch; ++n) {
    Image right;
    b.left.push_back(TexturedPair(width, height, 10 + n, width / 32, &right));
    b.right.push_back(right);
    b.pyramids.push_back(BuildStereoPyramid(b.left.back(), b.right.back()));
    std::array<std::vector<float>, kPyramidLevels> d, g;
    for (int s = 0; s < kPyramidLevels; ++s) {
      const int w = width >> s, h = height >> s;
      d[s].resize(2 * static_cast<std::size_t>(w) * h);
      for (float& v : d[s]) v = static_cast<float>(1.0 / 32 + 0.01 * (u(rng) - 0.5));
      g[s].assign(d[s].size(), 0.0f);
    }
    b.disparity.push_back(d);
    b.grad.push_back(g);
  }
  return b;
}

void RunBatch(Batch& b, const StereoLossOptions& options, bool backward, StereoLossWorkspace* ws) {
  for (int n = 0; n < kBatch; ++n) {
    std::array<const float*, kPyramidLevels> d;
    std::array<float*, kPyramidLevels> g;
    for (int s = 0; s < kPyramidLevels; ++s) {
      d[s] = b.disparity[n][s].data();
      g[s] = backward ? b.grad[n][s].data() : nullptr;
    }
    const LossTerms terms = StereoLossForwardBackward<float>(b.pyramids[n], d, g, 1.0 / kBatch, options,
                                                             nullptr, ws);
    benchmark::DoNotOptimize(terms.total);
  }
}

void BM_StereoLossForwardBackward(benchmark::State& state) {
  Batch b = MakeBatch(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const bool backward = state.range(2) != 0;
  StereoLossWorkspace ws;
  StereoLossOptions options;
  if (state.range(3) != 0) options.appearance = AppearanceLoss::kSsimL1;
  RunBatch(b, options, backward, &ws);  // sizes the workspace
  for (auto _ : state) RunBatch(b, options, backward, &ws);
  state.SetItemsProcessed(state.iterations() * kBatch);
  state.SetLabel(std::string(backward ? "batch 4, forward + backward" : "batch 4, forward only") +
                 (state.range(3) != 0 ? ", ssim_l1" : ", paper"));
}
// Args: width, height, backward, appearance (0: the paper's ZNCC + L1, 1: ssim_l1).
BENCHMARK(BM_StereoLossForwardBackward)
    ->Args({512, 256, 1, 0})
    ->Args({512, 256, 0, 0})
    ->Args({256, 128, 1, 0})
    ->Args({512, 256, 1, 1})
    ->Args({256, 128, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Rebuilt in place every step, as a trainer keeping one pyramid per batch slot does.
void BM_BuildStereoPyramid(benchmark::State& state) {
  Image right;
  const Image left = TexturedPair(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 1, 16, &right);
  StereoPyramid p;
  for (auto _ : state) {
    BuildStereoPyramid(left, right, &p);
    benchmark::DoNotOptimize(p.left[0].data.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("one pair, storage reused");
}
BENCHMARK(BM_BuildStereoPyramid)->Args({512, 256})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace zdepth

BENCHMARK_MAIN();
