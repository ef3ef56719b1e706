// Times the three passes of every DepthNet convolution separately, as oneDNN's verbose log
// reports the peer's (forward, backward-data, backward-weights), so that
// benchmarks/roofline.sh can put them side by side per layer against the FMA peak:
//   forward  Conv2dForward (bias and activation epilogue included)
//   weights  Conv2dBackward without dL/din (activation derivative, dW, db)
//   data     Conv2dBackward with dL/din minus the above
// Layer shapes follow src/nn/depth_net.cpp for the paper's DepthNetConfig: encoder block i is
// a stride-2 then a stride-1 k_i x k_i conv; decoder stage j upsamples x2, then upconv_j
// (3x3) and iconv_j (3x3 over upconv_j ++ skip enc_{j-1} ++ the upsampled disparity for
// j <= 3), and heads disp_j (2 channels) for j <= 4. Prints one JSON line per layer.
//
//   layer_passes_benchmark --height 256 --width 512 --batch 4 --threads 2 --reps 3 [--layers iconv1,upconv1]

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/io/json_writer.h"
#include "src/nn/conv2d.h"
#include "src/nn/network_config.h"

DEFINE_int32(height, 256, "network input height (multiple of 128)");
DEFINE_int32(width, 512, "network input width (multiple of 128)");
DEFINE_int32(batch, 4, "images per pass");
DEFINE_int32(threads, 0, "OpenMP threads (0: all cores)");
DEFINE_int32(reps, 3, "timed repetitions per pass (the median is reported)");
DEFINE_string(layers, "", "comma-separated layer names to time (empty: every layer)");

namespace zdepth::nn {
namespace {

struct Layer {
  std::string name;
  Conv2dShape shape;
};

std::vector<Layer> DepthNetLayers(const DepthNetConfig& c, int batch, int height, int width) {
  std::vector<Layer> layers;
  int h = height, w = width, ch = c.in_channels;
  std::vector<int> enc_h, enc_w, enc_c;
  for (int i = 0; i < kEncoderBlocks; ++i) {
    const int k = c.encoder_kernels[i], out = c.encoder_channels[i];
    const Conv2dShape a = Conv2dShape::Make(batch, ch, h, w, out, k, 2, Activation::kElu);
    layers.push_back({"enc" + std::to_string(i + 1) + "a", a});
    h = a.out_height();
    w = a.out_width();
    layers.push_back({"enc" + std::to_string(i + 1) + "b", Conv2dShape::Make(batch, out, h, w, out, k, 1, Activation::kElu)});
    ch = out;
    enc_h.push_back(h);
    enc_w.push_back(w);
    enc_c.push_back(out);
  }
  for (int d = 0; d < kEncoderBlocks; ++d) {
    const int j = kEncoderBlocks - d, out = c.decoder_channels[d];
    h *= 2;
    w *= 2;
    layers.push_back({"upconv" + std::to_string(j), Conv2dShape::Make(batch, ch, h, w, out, 3, 1, Activation::kElu)});
    const int in = out + (j >= 2 ? enc_c[j - 2] : 0) + (j <= 3 ? 2 : 0);
    layers.push_back({"iconv" + std::to_string(j), Conv2dShape::Make(batch, in, h, w, out, 3, 1, Activation::kElu)});
    if (j <= kDisparityScales)
      layers.push_back({"disp" + std::to_string(j),
                        Conv2dShape::Make(batch, out, h, w, 2, 3, 1, Activation::kSigmoid, c.disparity_scale)});
    ch = out;
  }
  return layers;
}

template <typename F>
double MedianMs(int reps, F&& pass) {
  pass();  // warm-up: workspace growth, first touch
  std::vector<double> ms;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    pass();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void Run() {
  const auto layers = DepthNetLayers(DepthNetConfig::Paper(), FLAGS_batch, FLAGS_height, FLAGS_width);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const std::string wanted = "," + FLAGS_layers + ",";
  for (const Layer& l : layers) {
    if (!FLAGS_layers.empty() && wanted.find("," + l.name + ",") == std::string::npos) continue;
    const Conv2dShape& s = l.shape;
    auto filled = [&](std::size_t n) {
      std::vector<float> v(n);
      for (float& x : v) x = 0.1f * u(rng);
      return v;
    };
    // The upconvs run as the network runs them: fused with their nearest x2 upsampling, from
    // the quarter-size input x and to dL/dx, where Conv2dUpsampledFused (UpConv).
    const bool fused = l.name.rfind("upconv", 0) == 0 && Conv2dUpsampledFused(s);
    const auto in = filled(fused ? s.in_count() / 4 : s.in_count()), w = filled(s.weight_count());
    const auto b = filled(s.out_channels), g0 = filled(s.out_count());
    std::vector<float> out(s.out_count()), g(s.out_count()), din(in.size()), dw(s.weight_count()), db(s.out_channels);
    ConvWorkspace ws;
    auto forward = [&] {
      fused ? Conv2dUpsampledForward(s, in.data(), w.data(), b.data(), out.data(), &ws)
            : Conv2dForward(s, in.data(), w.data(), b.data(), out.data(), &ws);
    };
    auto backward = [&](float* d) {
      g = g0;
      fused ? Conv2dUpsampledBackward(s, in.data(), w.data(), out.data(), g.data(), d, false, dw.data(), db.data(), &ws)
            : Conv2dBackward(s, in.data(), w.data(), out.data(), g.data(), d, false, dw.data(), db.data(), &ws);
    };
    const double fwd = MedianMs(FLAGS_reps, forward);
    const double weights = MedianMs(FLAGS_reps, [&] { backward(nullptr); });
    const double full = MedianMs(FLAGS_reps, [&] { backward(din.data()); });
    const double copy = MedianMs(FLAGS_reps, [&] { g = g0; });
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    j["layer"] = l.name;
    j["conv_layout"] = ConvLayoutName(ActiveConvLayout());
    j["fused_upsample"] = fused;
    j["mb"] = s.batch;
    j["ic"] = s.in_channels;
    j["oc"] = s.out_channels;
    j["ih"] = s.in_height;
    j["iw"] = s.in_width;
    j["k"] = s.kernel;
    j["s"] = s.stride;
    j["gmac"] = s.macs() / 1e9;
    j["forward_ms"] = fwd;
    j["backward_weights_ms"] = std::max(0.0, weights - copy);
    j["backward_data_ms"] = std::max(0.0, full - weights);
    std::printf("%s\n", JsonLine(j).c_str());
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace zdepth::nn

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (FLAGS_threads < 0 || FLAGS_batch < 1 || FLAGS_reps < 1) LOG(FATAL) << "--threads >= 0, --batch >= 1, --reps >= 1";
  if (FLAGS_height % 128 != 0 || FLAGS_width % 128 != 0 || FLAGS_height < 128 || FLAGS_width < 128)
    LOG(FATAL) << "--height and --width must be positive multiples of 128";
  if (FLAGS_threads > 0) omp_set_num_threads(FLAGS_threads);
  zdepth::nn::Run();
  return 0;
}
