// Times DepthNet inference or a training step of our CPU trainer and prints one JSON line in
// the shape of the PyTorch peer's (../shared/bench/depthnet_torch.py), so that
// benchmarks/compare_pytorch.sh can put the two side by side.
//
//   trainer_benchmark --mode fwd   --height 256 --width 512 --batch 1   (DepthNet; peer: fwd)
//   trainer_benchmark --mode fwdc  --height 256 --width 512 --batch 1   (DepthNet + ConfidenceNet; peer: fwdc)
//   trainer_benchmark --mode train --height 256 --width 512 --batch 4   (DepthNet, mean-disparity loss,
//                     Adam; peer: train --loss mean)
//   trainer_benchmark --mode step  --height 256 --width 512 --batch 4   (the full training step:
//                     DepthNet + ConfidenceNet + all losses + Adam, src/trainer/trainer.h)
//   trainer_benchmark --mode count --height 256 --width 512            (parameters and MACs)
//   ... --profile    also prints the per-layer table (wall time per conv, forward/backward)
//   ... --net half   another of train's network sizes (the study trains half at 256x128)
//   ... --precision bf16   bf16 convolution operands, as train --precision (src/nn/conv_precision.h)

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/io/json_writer.h"
#include "src/nn/confidence_net.h"
#include "src/nn/conv2d.h"
#include "src/nn/conv_kernel_choice.h"
#include "src/nn/conv_precision.h"
#include "src/nn/depth_net.h"
#include "src/trainer/trainer.h"
#include "src/training/training_options.h"

DEFINE_string(mode, "fwd",
              "fwd: DepthNet forward; fwdc: DepthNet + ConfidenceNet forward; train: DepthNet forward + "
              "backward of the mean disparity + Adam; step: full training step (both networks, all "
              "losses, Adam); count: sizes only");
DEFINE_int32(height, 256, "input height (multiple of 128)");
DEFINE_int32(width, 512, "input width (multiple of 128)");
DEFINE_int32(batch, 1, "images per step");
DEFINE_int32(warm, 2, "untimed steps first");
DEFINE_int32(reps, 7, "timed steps (the median is reported)");
DEFINE_int32(threads, 0, "OpenMP threads (0: all cores)");
DEFINE_bool(profile, false, "print the per-layer time table");
DEFINE_bool(cpu_clock, false, "profile with process CPU time (tuning with --threads 1 on a busy machine)");
DEFINE_uint64(seed, 1, "weight and input seed");
DEFINE_string(net, "paper",
              "network size, as train's --net: paper (the peer's), half, quarter or tiny");
DEFINE_string(precision, "fp32", "convolution operands, as train's --precision: fp32 or bf16");

namespace zdepth::nn {
namespace {

// Busy CPU time of the whole machine (jiffies of /proc/stat's first line, idle and iowait
// excluded): with our own CPU time it gives how many cores other processes used while we
// measured, the peer's "other_cores".
double MachineBusySeconds() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (f == nullptr) return 0.0;
  unsigned long long v[8] = {};
  const int got = std::fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4],
                              &v[5], &v[6], &v[7]);
  std::fclose(f);
  if (got != 8) return 0.0;
  const unsigned long long busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
  return static_cast<double>(busy) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double OwnCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

void PrintProfile(const LayerProfiler& profiler, int steps) {
  std::vector<LayerTiming> rows = profiler.timings();
  double total = 0.0;
  for (const auto& r : rows) total += r.forward_s + r.backward_s;
  std::sort(rows.begin(), rows.end(), [](const LayerTiming& a, const LayerTiming& b) {
    return a.forward_s + a.backward_s > b.forward_s + b.backward_s;
  });
  std::printf("%-12s %10s %9s %9s %7s %9s %9s\n", "layer", "GMAC", "fwd_ms", "bwd_ms", "share", "fwd_GF/s",
              "bwd_GF/s");
  for (const auto& r : rows) {
    const double f = r.forward_s / steps, b = r.backward_s / steps;
    const double per_call_f = r.forward_calls ? r.forward_s / r.forward_calls : 0.0;
    const double per_call_b = r.backward_calls ? r.backward_s / r.backward_calls : 0.0;
    std::printf("%-12s %10.3f %9.2f %9.2f %6.1f%% %9.1f %9.1f\n", r.name.c_str(), r.macs / 1e9, 1e3 * f, 1e3 * b,
                100.0 * (r.forward_s + r.backward_s) / total, per_call_f > 0 ? 2 * r.macs / per_call_f / 1e9 : 0.0,
                per_call_b > 0 ? 4 * r.macs / per_call_b / 1e9 : 0.0);
  }
}

struct Timing {
  std::vector<double> times;
  double median = 0.0, min = 0.0;
  double faults_per_step = 0.0;  // minor page faults: 0 once every buffer is reused
  double self_cores = 0.0, other_cores = 0.0;  // cores used by us / by other processes
};

template <typename F>
Timing TimeSteps(F&& step, LayerProfiler* a, LayerProfiler* b) {
  for (int i = 0; i < FLAGS_warm; ++i) step();
  for (LayerProfiler* p : {a, b})
    if (p != nullptr) {
      p->Enable(FLAGS_profile);
      p->UseCpuClock(FLAGS_cpu_clock);
    }
  Timing t;
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  const double busy0 = MachineBusySeconds(), own0 = OwnCpuSeconds(), wall0 = omp_get_wtime();
  for (int i = 0; i < FLAGS_reps; ++i) {
    const double t0 = omp_get_wtime();
    step();
    t.times.push_back(omp_get_wtime() - t0);
  }
  const double wall = omp_get_wtime() - wall0, own = OwnCpuSeconds() - own0;
  t.self_cores = own / wall;
  t.other_cores = (MachineBusySeconds() - busy0 - own) / wall;
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  t.faults_per_step = static_cast<double>(after.ru_minflt - before.ru_minflt) / FLAGS_reps;
  std::vector<double> sorted = t.times;
  std::sort(sorted.begin(), sorted.end());
  t.median = sorted[sorted.size() / 2];
  t.min = sorted.front();
  return t;
}

void PrintJson(const Timing& t, double macs_per_image, double flop) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["mode"] = FLAGS_mode;
  j["W"] = FLAGS_width;
  j["H"] = FLAGS_height;
  j["batch"] = FLAGS_batch;
  j["net"] = FLAGS_net;
  j["precision"] = FLAGS_precision;
  j["bf16_native"] = Bf16Native();
  j["threads"] = omp_get_max_threads();
  j["macs_per_image_G"] = macs_per_image / 1e9;
  j["median_s"] = t.median;
  j["min_s"] = t.min;
  j["times"] = t.times;
  j["imgs_per_s"] = FLAGS_batch / t.median;
  j["GFLOPs_per_s"] = flop / t.median / 1e9;
  j["peak_rss_MB"] = PeakRssMb();
  j["page_faults_per_step"] = t.faults_per_step;
  j["self_cores"] = t.self_cores;
  j["other_cores"] = t.other_cores;
  j["conv_layout"] = ConvLayoutName(ActiveConvLayout());
  // The kernels the timed steps ran (measured in the warm-up steps, or read from the cache).
  const KernelChoices& kernels = KernelChoices::Global();
  j["kernel_policy"] = ActiveKernelPolicy() == KernelPolicy::kMeasured ? "measured" : "rules";
  j["kernel_tuning_s"] = kernels.tuning_seconds();
  j["kernels"] = kernels.Snapshot();
  std::printf("%s\n", JsonLine(j).c_str());
}

std::vector<float> RandomValues(std::size_t n, std::uint64_t seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

int Run() {
  if (FLAGS_mode != "fwd" && FLAGS_mode != "fwdc" && FLAGS_mode != "train" && FLAGS_mode != "step" &&
      FLAGS_mode != "count")
    LOG(FATAL) << "--mode must be fwd, fwdc, train, step or count, got " << FLAGS_mode;
  if (FLAGS_reps < 1 || FLAGS_warm < 0 || FLAGS_batch < 1) LOG(FATAL) << "--reps >= 1, --warm >= 0, --batch >= 1";
  NetworkSize size = NetworkSize::kPaper;
  if (!ParseNetworkSize(FLAGS_net, &size)) LOG(FATAL) << "--net must be paper, half, quarter or tiny, got " << FLAGS_net;
  const DepthNetConfig depth_config = DepthConfigFor(size);
  const ConfidenceNetConfig confidence_config = ConfidenceConfigFor(size);
  ConvPrecision precision = ConvPrecision::kFp32;
  if (!ParseConvPrecision(FLAGS_precision, &precision))
    LOG(FATAL) << "--precision must be fp32 or bf16, got " << FLAGS_precision;
  const ScopedConvPrecision scoped_precision(precision);  // before any network is shaped
  if (FLAGS_threads > 0) omp_set_num_threads(FLAGS_threads);
  const int n = FLAGS_batch, h = FLAGS_height, w = FLAGS_width;
  if (FLAGS_mode == "count") {
    const DepthNet<float> depth(depth_config);
    const ConfidenceNet<float> conf(confidence_config);
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    j["W"] = w;
    j["H"] = h;
    j["depthnet_params"] = depth.parameter_count();
    j["conf_params"] = conf.parameter_count();
    j["depthnet_GMACs"] = depth.MacsPerImage(h, w) / 1e9;
    j["conf_GMACs"] = conf.MacsPerImage(h, w) / 1e9;
    std::printf("%s\n", JsonLine(j).c_str());
    return 0;
  }
  if (FLAGS_mode == "step") {
    // Random views like the peer's torch.rand pair: the same arithmetic as real images.
    std::vector<Image> lefts(n), rights(n);
    for (int b = 0; b < n; ++b) {
      lefts[b] = Image(w, h, 3);
      rights[b] = Image(w, h, 3);
      lefts[b].data = RandomValues(lefts[b].data.size(), FLAGS_seed + 2 * b);
      rights[b].data = RandomValues(rights[b].data.size(), FLAGS_seed + 2 * b + 1);
    }
    std::vector<const Image*> lp, rp;
    for (int b = 0; b < n; ++b) {
      lp.push_back(&lefts[b]);
      rp.push_back(&rights[b]);
    }
    StereoBatch batch;
    batch.Set(lp, rp);
    TrainerOptions options;
    options.seed = FLAGS_seed;
    options.total_steps = FLAGS_warm + FLAGS_reps;
    options.depth = depth_config;
    options.confidence = confidence_config;
    Trainer trainer(options);
    // The batch (input tensor, each pair's 4-scale pyramid) is rebuilt every step, as for a
    // new batch in training; the peer resamples its images inside its loss too.
    const Timing t = TimeSteps(
        [&] {
          batch.Set(lp, rp);
          trainer.Step(batch);
        },
        &trainer.depth_net().profiler(), &trainer.confidence_net().profiler());
    const double macs = trainer.depth_net().MacsPerImage(h, w) + trainer.confidence_net().MacsPerImage(h, w);
    PrintJson(t, macs, 6.0 * macs * n);
    if (FLAGS_profile) {
      PrintProfile(trainer.depth_net().profiler(), FLAGS_reps);
      PrintProfile(trainer.confidence_net().profiler(), FLAGS_reps);
    }
    return 0;
  }
  DepthNet<float> net(depth_config);
  net.parameters().InitGlorot(FLAGS_seed);
  ConfidenceNet<float> conf(confidence_config);
  conf.parameters().InitGlorot(FLAGS_seed + 1);
  Adam<float> adam(net.parameter_count(), HalfwayDecaySchedule{1e-4, FLAGS_warm + FLAGS_reps, 0.5});
  const std::vector<float> input = RandomValues(static_cast<std::size_t>(n) * 3 * h * w, FLAGS_seed);
  const bool train = FLAGS_mode == "train", with_conf = FLAGS_mode == "fwdc";
  auto step = [&] {
    net.Forward(input.data(), n, h, w);
    if (with_conf) conf.Forward(input.data(), n, h, w);
    if (!train) return;
    net.parameters().ZeroGradients();
    for (int s = 0; s < kDisparityScales; ++s) {
      // The gradient of the mean disparity: the peer's "--loss mean" (which also runs Adam).
      Tensor<float>& g = net.disparity_gradient(s);
      std::fill(g.data(), g.data() + g.count(), 1.0f / static_cast<float>(g.count()));
    }
    net.Backward();
    adam.Step(&net.parameters());
  };
  const Timing t = TimeSteps(step, &net.profiler(), with_conf ? &conf.profiler() : nullptr);
  const double macs = net.MacsPerImage(h, w) + (with_conf ? conf.MacsPerImage(h, w) : 0.0);
  PrintJson(t, macs, (train ? 6.0 : 2.0) * macs * n);
  if (FLAGS_profile) {
    PrintProfile(net.profiler(), FLAGS_reps);
    if (with_conf) PrintProfile(conf.profiler(), FLAGS_reps);
  }
  return 0;
}

}  // namespace
}  // namespace zdepth::nn

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return zdepth::nn::Run();
}
