// Google Benchmark of single convolutions with the shapes of DepthNet's layers at 512 x 256:
// forward, backward without dL/din (activation derivative, dW, db) and full backward, so the
// cost of each pass can be read off per layer shape. Times and rates are CPU time of the main
// thread: run with OMP_NUM_THREADS=1 (kernel tuning on a shared machine).
//   build/benchmarks/conv_benchmark --benchmark_filter=Backward

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "src/nn/conv2d.h"
#include "src/nn/conv2d_gemm.h"

namespace zdepth::nn {
namespace {

struct LayerShape {
  const char* name;
  int ci, h, w, co, k, s;
};

// Input sizes of DepthNet layers for a 512 x 256 image (one per distinct kernel path).
const LayerShape kLayers[] = {
    {"enc1a", 3, 256, 512, 32, 7, 2},   {"enc1b", 32, 128, 256, 32, 7, 1}, {"enc2a", 32, 128, 256, 64, 5, 2},
    {"enc2b", 64, 64, 128, 64, 5, 1},   {"enc3b", 128, 32, 64, 128, 3, 1}, {"enc4b", 256, 16, 32, 256, 3, 1},
    {"enc5b", 512, 8, 16, 512, 3, 1},   {"enc7b", 512, 2, 4, 512, 3, 1},   {"upconv1", 32, 256, 512, 16, 3, 1},
    {"iconv1", 18, 256, 512, 16, 3, 1}, {"upconv2", 64, 128, 256, 32, 3, 1}, {"upconv3", 128, 64, 128, 64, 3, 1},
    {"iconv5", 512, 16, 32, 256, 3, 1}, {"iconv6", 1024, 8, 16, 512, 3, 1}, {"disp1", 16, 256, 512, 2, 3, 1},
};

struct Fixture {
  Conv2dShape s;
  std::vector<float> in, w, b, out, g, din, dw, db;
  ConvWorkspace ws;
  Fixture(const LayerShape& l, int batch) : s(Conv2dShape::Make(batch, l.ci, l.h, l.w, l.co, l.k, l.s, Activation::kElu)) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1, 1);
    auto fill = [&](std::vector<float>* v, std::size_t n) {
      v->resize(n);
      for (auto& x : *v) x = u(rng);
    };
    fill(&in, s.in_count());
    fill(&w, s.weight_count());
    fill(&b, s.out_channels);
    out.resize(s.out_count());
    fill(&g, s.out_count());
    din.resize(s.in_count());
    dw.resize(s.weight_count());
    db.resize(s.out_channels);
    Conv2dForward(s, in.data(), w.data(), b.data(), out.data(), &ws);
  }
};

void Report(benchmark::State& state, const Conv2dShape& s, double passes) {
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * passes * s.macs() * state.iterations() / 1e9,
                                                 benchmark::Counter::kIsRate);
}

void BM_Forward(benchmark::State& state) {
  Fixture f(kLayers[state.range(0)], static_cast<int>(state.range(1)));
  for (auto _ : state) Conv2dForward(f.s, f.in.data(), f.w.data(), f.b.data(), f.out.data(), &f.ws);
  state.SetLabel(kLayers[state.range(0)].name);
  Report(state, f.s, 1.0);
}

void BM_BackwardWeights(benchmark::State& state) {
  Fixture f(kLayers[state.range(0)], static_cast<int>(state.range(1)));
  for (auto _ : state)
    Conv2dBackward(f.s, f.in.data(), f.w.data(), f.out.data(), f.g.data(), static_cast<float*>(nullptr), false, f.dw.data(), f.db.data(),
                   &f.ws);
  state.SetLabel(kLayers[state.range(0)].name);
  Report(state, f.s, 1.0);
}

void BM_Backward(benchmark::State& state) {
  Fixture f(kLayers[state.range(0)], static_cast<int>(state.range(1)));
  for (auto _ : state)
    Conv2dBackward(f.s, f.in.data(), f.w.data(), f.out.data(), f.g.data(), f.din.data(), false, f.dw.data(),
                   f.db.data(), &f.ws);
  state.SetLabel(kLayers[state.range(0)].name);
  Report(state, f.s, 2.0);
}

void Layers(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < static_cast<int>(sizeof(kLayers) / sizeof(kLayers[0])); ++i) b->Args({i, 1});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

// The same passes on the im2col + GEMM path (conv2d_gemm.h), the peer of the production
// kernels on every machine.
void BM_ForwardGemm(benchmark::State& state) {
  Fixture f(kLayers[state.range(0)], static_cast<int>(state.range(1)));
  for (auto _ : state) Conv2dForwardGemm(f.s, f.in.data(), f.w.data(), f.b.data(), f.out.data(), &f.ws);
  state.SetLabel(kLayers[state.range(0)].name);
  Report(state, f.s, 1.0);
}

void BM_BackwardWeightsGemm(benchmark::State& state) {
  Fixture f(kLayers[state.range(0)], static_cast<int>(state.range(1)));
  for (auto _ : state)
    Conv2dBackwardGemm(f.s, f.in.data(), f.w.data(), f.out.data(), f.g.data(), nullptr, false, f.dw.data(),
                       f.db.data(), &f.ws);
  state.SetLabel(kLayers[state.range(0)].name);
  Report(state, f.s, 1.0);
}

void BM_BackwardGemm(benchmark::State& state) {
  Fixture f(kLayers[state.range(0)], static_cast<int>(state.range(1)));
  for (auto _ : state)
    Conv2dBackwardGemm(f.s, f.in.data(), f.w.data(), f.out.data(), f.g.data(), f.din.data(), false, f.dw.data(),
                       f.db.data(), &f.ws);
  state.SetLabel(kLayers[state.range(0)].name);
  Report(state, f.s, 2.0);
}

BENCHMARK(BM_Forward)->Apply(Layers);
BENCHMARK(BM_ForwardGemm)->Apply(Layers);
BENCHMARK(BM_BackwardWeightsGemm)->Apply(Layers);
BENCHMARK(BM_BackwardGemm)->Apply(Layers);
BENCHMARK(BM_BackwardWeights)->Apply(Layers);
BENCHMARK(BM_Backward)->Apply(Layers);

}  // namespace
}  // namespace zdepth::nn

BENCHMARK_MAIN();
