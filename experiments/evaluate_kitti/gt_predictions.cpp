// Stand-in predictions for exercising evaluate_kitti before a trained network exists: the
// test set's own GT disparity (src/eval/kitti_test_set.h) with seeded noise, written as
// monodepth's disparities.npy (fraction of the width) plus a confidence .npy. These are NOT
// a network's predictions; every figure computed from them measures the noise put in.
//
//   evaluate_kitti_gt_predictions --split dense --gt_path WORLD --out_disp D.npy --out_conf C.npy
//
// Per pixel with GT disparity g (px): d = g exp(noise n), n ~ N(0, 1); with probability
// outlier_fraction instead d = g u, u ~ U(0.3, 2) (gross errors, D1 and a1 outliers).
// Pixels without GT get fill_disparity px. Confidence = exp(-|ln(d / g)| / (2 noise)) times
// v ~ U(1 - confidence_mix, 1): informative, not perfect. --constant_disparity c > 0 writes
// c (fraction of the width) everywhere and a uniform random confidence instead.

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "src/eval/kitti_test_set.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"

DEFINE_string(split, "dense", "Whose GT: dense (proj_depth; also for the eigen list) or kitti (disp_noc_0).");
DEFINE_string(gt_path, "", "World root (dense) or its kitti2015 folder (kitti).");
DEFINE_string(filenames_file, "", "Test list; default as evaluate_kitti's.");
DEFINE_double(kitti_focal, 0, "kitti split: focal px, 0 = the width table (as evaluate_kitti).");
DEFINE_double(kitti_baseline, 0.54, "kitti split: baseline m (as evaluate_kitti).");
DEFINE_double(noise, 0.1, "Sigma of the log-normal disparity noise.");
DEFINE_double(outlier_fraction, 0.05, "Fraction of pixels replaced by a gross error g * U(0.3, 2).");
DEFINE_double(fill_disparity, 1.0, "Disparity (px) of pixels without GT.");
DEFINE_double(confidence_mix, 0.5, "Confidence = informative term x U(1 - mix, 1).");
DEFINE_double(constant_disparity, 0, "> 0: a constant prediction (fraction of the width) instead.");
DEFINE_uint64(seed, 7, "Seed of the noise.");
DEFINE_string(out_disp, "", "Output disparities .npy (N, H, W), fraction of the width.");
DEFINE_string(out_conf, "", "Output confidence .npy (optional).");

namespace zdepth {
namespace {

int Run() {
  if (FLAGS_gt_path.empty() || FLAGS_out_disp.empty()) throw InputError("give --gt_path and --out_disp");
  if (!(FLAGS_noise > 0.0) || FLAGS_outlier_fraction < 0.0 || FLAGS_outlier_fraction > 1.0 ||
      FLAGS_confidence_mix < 0.0 || FLAGS_confidence_mix > 1.0) {
    throw InputError("need --noise > 0 and --outlier_fraction, --confidence_mix in [0, 1]");
  }
  TestSetOptions o;
  o.split = ParseEvalSplit(FLAGS_split);
  if (o.split == EvalSplit::kEigen) throw InputError("--split eigen has sparse GT; use dense with the same list");
  o.gt_path = FLAGS_gt_path;
  o.filenames_file = FLAGS_filenames_file;
  o.kitti_focal = FLAGS_kitti_focal;
  o.kitti_baseline = FLAGS_kitti_baseline;
  const std::vector<TestFrame> frames = ListTestFrames(o);
  GroundTruthLoader loader(o);
  std::mt19937_64 rng(FLAGS_seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Image> disparities, confidences;
  for (const TestFrame& frame : frames) {
    const Image g = loader.Load(frame).disparity;
    Image d(g.width, g.height, 1), c(g.width, g.height, 1);
    for (std::size_t i = 0; i < g.data.size(); ++i) {
      if (FLAGS_constant_disparity > 0.0) {
        d.data[i] = static_cast<float>(FLAGS_constant_disparity);
        c.data[i] = static_cast<float>(unit(rng));
        continue;
      }
      double px = FLAGS_fill_disparity, confidence = unit(rng);
      if (g.data[i] > 0.0f) {
        px = unit(rng) < FLAGS_outlier_fraction ? g.data[i] * (0.3 + 1.7 * unit(rng))
                                                : g.data[i] * std::exp(FLAGS_noise * normal(rng));
        confidence = std::exp(-std::abs(std::log(px / g.data[i])) / (2.0 * FLAGS_noise)) *
                     (1.0 - FLAGS_confidence_mix * unit(rng));
      }
      d.data[i] = static_cast<float>(px / g.width);
      c.data[i] = static_cast<float>(confidence);
    }
    disparities.push_back(d);
    confidences.push_back(c);
  }
  kitti::WriteNpyFloatStack(FLAGS_out_disp, kitti::StackImages(disparities));
  if (!FLAGS_out_conf.empty()) kitti::WriteNpyFloatStack(FLAGS_out_conf, kitti::StackImages(confidences));
  std::printf("wrote %zu GT-derived stand-in predictions (%dx%d) to %s%s%s\n", frames.size(), disparities[0].width,
              disparities[0].height, FLAGS_out_disp.c_str(), FLAGS_out_conf.empty() ? "" : " and ",
              FLAGS_out_conf.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("GT-derived stand-in predictions: --gt_path WORLD --out_disp D.npy [--out_conf C.npy]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (argc > 1) {
    std::fprintf(stderr, "evaluate_kitti_gt_predictions: error: unexpected argument '%s'\n", argv[1]);
    return 1;
  }
  try {
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate_kitti_gt_predictions: error: %s\n", e.what());
    return 1;
  }
}
