// Measures the machine's fp32 FMA throughput (the ceiling of every convolution figure), so
// that speed reports can state the peak of the machine they ran on rather than a datasheet
// value. Each thread runs independent FMA chains (enough accumulators to cover the FMA
// latency on both ports) over registers only; prints one JSON line.
//
//   fma_peak_benchmark [--threads 2] [--seconds 1]

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <immintrin.h>
#include <omp.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "src/io/json_writer.h"

DEFINE_int32(threads, 0, "OpenMP threads (0: all cores)");
DEFINE_double(seconds, 1.0, "measuring time");

namespace {

#if defined(__AVX512F__)
constexpr int kLanes = 16;
using Vec = __m512;
inline Vec Set(float v) { return _mm512_set1_ps(v); }
inline Vec Fma(Vec a, Vec b, Vec c) { return _mm512_fmadd_ps(a, b, c); }
inline float Sum(Vec v) {
  alignas(64) float f[16];
  _mm512_store_ps(f, v);
  float s = 0.0f;
  for (float x : f) s += x;
  return s;
}
#elif defined(__AVX2__) && defined(__FMA__)
constexpr int kLanes = 8;
using Vec = __m256;
inline Vec Set(float v) { return _mm256_set1_ps(v); }
inline Vec Fma(Vec a, Vec b, Vec c) { return _mm256_fmadd_ps(a, b, c); }
inline float Sum(Vec v) {
  alignas(32) float f[8];
  _mm256_store_ps(f, v);
  return f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7];
}
#else
#error "fma_peak_benchmark needs AVX2+FMA or AVX-512"
#endif

constexpr int kChains = 12;
constexpr long kInner = 1 << 20;

// kInner iterations of kChains FMAs; returns a value depending on all of them.
float Burst(float seed) {
  Vec acc[kChains];
  for (int c = 0; c < kChains; ++c) acc[c] = Set(seed + c);
  const Vec a = Set(0.999999f), b = Set(1e-7f);
  for (long i = 0; i < kInner; ++i)
    for (int c = 0; c < kChains; ++c) acc[c] = Fma(acc[c], a, b);
  float s = 0.0f;
  for (int c = 0; c < kChains; ++c) s += Sum(acc[c]);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (FLAGS_threads > 0) omp_set_num_threads(FLAGS_threads);
  if (!(FLAGS_seconds > 0.0)) LOG(FATAL) << "--seconds must be > 0";
  Burst(1.0f);  // warm-up (clock ramp)
  long bursts = 0;
  float sink = 0.0f;
  int threads = 1;
  const double t0 = omp_get_wtime();
  double elapsed = 0.0;
#pragma omp parallel reduction(+ : bursts, sink)
  {
#pragma omp single
    threads = omp_get_num_threads();
    while (true) {
      sink += Burst(static_cast<float>(bursts));
      ++bursts;
      double now;
#pragma omp critical
      now = omp_get_wtime() - t0;
      if (now >= FLAGS_seconds) break;
    }
  }
  elapsed = omp_get_wtime() - t0;
  const double flop = 2.0 * kLanes * kChains * static_cast<double>(kInner) * bursts;
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["threads"] = threads;
  j["lanes"] = kLanes;
  j["seconds"] = elapsed;
  j["fp32_fma_peak_GFLOPs"] = flop / elapsed / 1e9;
  j["sink"] = sink;
  std::printf("%s\n", zdepth::JsonLine(j).c_str());
  return 0;
}
