// The study's reference predictions (issue 13), written as monodepth's .npy stacks so that
// build/experiments/evaluate_kitti scores them exactly as it scores a network:
//
//   --mode median_depth   a constant disparity at the training set's median GT depth
//                         (src/eval/median_depth.h), every pixel of every test image;
//                         also <out>.json with the median and the conversion used
//   --mode random         a uniform U(0, 1) confidence (seeded), the random order of the
//                         sparsification comparison
//   --mode stack          16-bit disparity PNGs (x256, px of each PNG's own width, as
//                         optimize_disparity's disp_ceres.png) as width fractions
//
//   study_references --mode median_depth --data_path W --filenames_file W/splits/train_files.txt
//                    --like P/disparities.npy --out const.npy
//   study_references --mode random --like P/confidences.npy --seed 1 --out random.npy
//   study_references --mode stack --pngs a.png,b.png --out optimizer.npy
//
// flags -> validate -> compute -> write.

#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "experiments/study/study_files.h"
#include "src/eval/median_depth.h"
#include "src/io/disparity_png.h"
#include "src/io/json_writer.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/npy.h"

DEFINE_string(mode, "", "median_depth, random or stack.");
DEFINE_string(out, "", "Output .npy (N, H, W) float32.");
DEFINE_string(like, "", "median_depth, random: a prediction stack whose shape (N, H, W) the output takes.");
DEFINE_string(data_path, "", "median_depth: the world root.");
DEFINE_string(filenames_file, "", "median_depth: the training list whose GT median is taken.");
DEFINE_uint64(seed, 1, "random: seed of the std::mt19937 draw.");
DEFINE_string(pngs, "", "stack: comma-separated 16-bit disparity PNGs, in test-list order.");

namespace zdepth {
namespace {

kitti::NpyFloatStack EmptyLike(const std::string& path) {
  if (path.empty()) throw InputError("--like is required with --mode " + FLAGS_mode);
  kitti::NpyFloatStack like = kitti::ReadNpyFloatStack(path);
  return like;
}

// Disparity = f B / (Z W) as a width fraction, with the calibration and GT width of the
// list's first frame: every frame of a world (and of a KITTI date) shares them.
kitti::NpyFloatStack MedianDepthPrediction() {
  if (FLAGS_data_path.empty() || FLAGS_filenames_file.empty())
    throw InputError("--mode median_depth needs --data_path and --filenames_file");
  kitti::NpyFloatStack out = EmptyLike(FLAGS_like);
  const MedianDepth median = MedianDenseDepth(FLAGS_data_path, FLAGS_filenames_file);
  const kitti::KittiRawFrame first = kitti::ParseKittiRawPath(kitti::ReadStereoList(FLAGS_filenames_file).at(0).left);
  const std::string calib =
      kitti::ResolveDataPath(FLAGS_data_path, kitti::CalibrationDir(first) + "/" + kitti::kCamToCamFileName);
  const kitti::FocalBaseline fb = kitti::FocalLengthBaseline(kitti::CalibrationFile::Read(calib), first.camera);
  const int width = kitti::ReadKittiDepthPng(
                        kitti::ResolveDataPath(FLAGS_data_path, kitti::GroundTruthDepthPath(first, first.camera)))
                        .width;
  const double fraction = fb.focal * fb.baseline / (median.metres * width);
  for (float& v : out.data) v = static_cast<float>(fraction);
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  json["median_depth_m"] = median.metres;
  json["pixels"] = median.pixels;
  json["frames"] = median.frames;
  json["focal_px"] = fb.focal;
  json["baseline_m"] = fb.baseline;
  json["image_width"] = width;
  json["disparity_fraction"] = fraction;
  json["list"] = FLAGS_filenames_file;
  WriteJsonFile(FLAGS_out + ".json", json);
  std::printf("study_references: median GT depth %.3f m over %lld pixels of %d frames -> disparity %.6f of the "
              "width (f %.2f px, B %.4f m, W %d)\n",
              median.metres, static_cast<long long>(median.pixels), median.frames, fraction, fb.focal, fb.baseline,
              width);
  return out;
}

kitti::NpyFloatStack RandomConfidence() {
  kitti::NpyFloatStack out = EmptyLike(FLAGS_like);
  std::mt19937 rng(static_cast<std::uint32_t>(FLAGS_seed));
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& v : out.data) v = u(rng);
  return out;
}

kitti::NpyFloatStack StackDisparityPngs() {
  const std::vector<std::string> pngs = SplitCommaList(FLAGS_pngs);
  if (pngs.empty()) throw InputError("--mode stack needs --pngs");
  std::vector<Image> fractions;
  for (const std::string& p : pngs) {
    Image d = ReadDisparityPng(p);
    if (!fractions.empty() && (d.width != fractions[0].width || d.height != fractions[0].height))
      throw InputError("'" + p + "' is " + std::to_string(d.width) + "x" + std::to_string(d.height) + ", '" +
                       pngs[0] + "' " + std::to_string(fractions[0].width) + "x" +
                       std::to_string(fractions[0].height));
    for (float& v : d.data) v /= static_cast<float>(d.width);
    fractions.push_back(std::move(d));
  }
  return kitti::StackImages(fractions);
}

int Run() {
  if (FLAGS_out.empty()) throw InputError("--out is required");
  kitti::NpyFloatStack out;
  if (FLAGS_mode == "median_depth") {
    out = MedianDepthPrediction();
  } else if (FLAGS_mode == "random") {
    out = RandomConfidence();
  } else if (FLAGS_mode == "stack") {
    out = StackDisparityPngs();
  } else {
    throw InputError("--mode must be median_depth, random or stack, not '" + FLAGS_mode + "'");
  }
  kitti::WriteNpyFloatStack(FLAGS_out, out);
  std::printf("study_references: wrote %s (%d x %d x %d)\n", FLAGS_out.c_str(), out.count, out.height, out.width);
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("Reference predictions of the study: median-depth constant, random confidence, PNG stack.");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    if (argc > 1) throw zdepth::InputError(std::string("unexpected argument '") + argv[1] + "'");
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "study_references: error: %s\n", e.what());
  }
  return 1;
}
