// Evaluation of predicted disparities (and confidences) with the field's protocols:
// monodepth's evaluate_kitti.py for the Eigen split (velodyne GT) and the KITTI 2015
// split (D1-all), the same measures on dense GT, and the confidence metrics of Poggi et
// al. (CVPR 2020) plus the stereo-style D1 AUC (issue 12). The flags are the script's.
//
//   evaluate_kitti --split eigen --predicted_disp_path disparities.npy --gt_path KITTI_RAW/ --garg_crop
//   evaluate_kitti --split kitti --predicted_disp_path disparities.npy --gt_path KITTI_2015/
//   evaluate_kitti --split dense --predicted_disp_path D.npy --predicted_conf_path C.npy --gt_path WORLD/
//
// flags -> validate (protocol, predictions, list) -> evaluate image by image -> report:
// the table on stdout, <out>/metrics.json, per_image.csv, and with a confidence
// sparsification.png and sparsification.csv.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "experiments/evaluate_kitti/sparsification_plot.h"
#include "src/eval/kitti_evaluation.h"
#include "src/eval/kitti_report.h"
#include "src/eval/kitti_test_set.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"

DEFINE_string(split, "", "eigen (velodyne GT), kitti (KITTI 2015 disp_noc_0) or dense (proj_depth PNGs).");
DEFINE_string(predicted_disp_path, "",
              "Predicted disparities, .npy float32 (N, H, W), as a fraction of the image width "
              "(monodepth's disparities.npy); any H x W, resized bilinearly to each GT.");
DEFINE_string(gt_path, "", "KITTI raw root (eigen, dense) or KITTI 2015 root (kitti).");
DEFINE_string(filenames_file, "",
              "Test list in monodepth's format; default <gt_path>/eigen_test_files.txt (eigen, "
              "dense) or every training/disp_noc_0/<6 digits>_10.png (kitti).");
DEFINE_double(min_depth, 1e-3, "Minimum depth in metres (the script's default).");
DEFINE_double(max_depth, 80, "Maximum depth in metres (the script's default; 50 for the Garg cap).");
DEFINE_bool(garg_crop, false, "Crop of Garg et al. ECCV 2016 (eigen, dense).");
DEFINE_bool(eigen_crop, false, "Crop of Eigen et al. NIPS 2014 (eigen, dense).");
DEFINE_string(d1_rule, "monodepth",
              "D1 outlier: monodepth (|e| >= 3 px and >= 5 %, the published tables) or devkit "
              "(KITTI's strict > on both).");
DEFINE_string(predicted_conf_path, "",
              "Optional predicted confidence, .npy float32 (N, H, W), higher = more confident.");
DEFINE_string(out, "results/evaluate_kitti", "Output folder (created).");
DEFINE_double(kitti_focal, 0,
              "kitti split: focal length in px; 0 = the script's table by width (1242, 1241, 1224, 1238).");
DEFINE_double(kitti_baseline, 0.54,
              "kitti split: baseline in metres; the script's 0.54 (KITTI's is about 0.532).");
DEFINE_string(velodyne_depth, "velodyne_x",
              "eigen split GT depth: velodyne_x (the script's, about 0.27 m beyond the camera) or camera_z.");
DEFINE_int32(sparsification_steps, 20, "Sparsification steps (20 = 5 % each, Poggi et al. use 5 %).");
DEFINE_uint64(seed, 1, "Seed of the random sparsification order (image i uses seed + i).");

namespace zdepth {
namespace {

bool FlagGiven(const char* name) { return !google::GetCommandLineFlagInfoOrDie(name).is_default; }

struct Setup {
  TestSetOptions test_set;
  EvaluationOptions evaluation;
  EvaluationRun run;
};

Setup ValidateFlags() {
  if (FLAGS_split.empty()) throw InputError("give --split eigen|kitti|dense");
  if (FLAGS_predicted_disp_path.empty()) throw InputError("give --predicted_disp_path (a .npy file)");
  if (FLAGS_gt_path.empty()) throw InputError("give --gt_path");
  if (FLAGS_garg_crop && FLAGS_eigen_crop) throw InputError("choose one of --garg_crop and --eigen_crop");
  if (!(FLAGS_min_depth > 0.0) || !(FLAGS_min_depth < FLAGS_max_depth)) {
    throw InputError("need 0 < --min_depth < --max_depth, got " + std::to_string(FLAGS_min_depth) + " and " +
                     std::to_string(FLAGS_max_depth));
  }
  if (FLAGS_kitti_focal < 0.0 || !(FLAGS_kitti_baseline > 0.0)) {
    throw InputError("need --kitti_focal >= 0 and --kitti_baseline > 0");
  }
  if (FLAGS_sparsification_steps < 1) throw InputError("--sparsification_steps must be >= 1");
  Setup s;
  s.test_set.split = ParseEvalSplit(FLAGS_split);
  s.test_set.gt_path = FLAGS_gt_path;
  s.test_set.filenames_file = FLAGS_filenames_file;
  s.test_set.kitti_focal = FLAGS_kitti_focal;
  s.test_set.kitti_baseline = FLAGS_kitti_baseline;
  if (FLAGS_velodyne_depth == "camera_z") s.test_set.velodyne.depth = kitti::VelodyneDepthKind::kCameraZ;
  else if (FLAGS_velodyne_depth != "velodyne_x")
    throw InputError("--velodyne_depth must be velodyne_x or camera_z, not '" + FLAGS_velodyne_depth + "'");
  EvaluationOptions& e = s.evaluation;
  e.split = s.test_set.split;
  e.min_depth = FLAGS_min_depth;
  e.max_depth = FLAGS_max_depth;
  e.crop = FLAGS_garg_crop ? EvalCrop::kGarg : FLAGS_eigen_crop ? EvalCrop::kEigen : EvalCrop::kNone;
  try {
    e.d1_rule = ParseD1Rule(FLAGS_d1_rule);
  } catch (const std::invalid_argument& err) {
    throw InputError(err.what());
  }
  e.steps = FLAGS_sparsification_steps;
  e.seed = FLAGS_seed;
  if (e.split == EvalSplit::kKitti && e.crop != EvalCrop::kNone) {
    std::printf("note: --%s_crop has no effect on the kitti split (as in monodepth's script)\n",
                e.crop == EvalCrop::kGarg ? "garg" : "eigen");
  }
  if (e.split != EvalSplit::kKitti && (FlagGiven("kitti_focal") || FlagGiven("kitti_baseline"))) {
    std::printf("note: --kitti_focal / --kitti_baseline apply to the kitti split only\n");
  }
  s.run = {FLAGS_split,  FLAGS_predicted_disp_path, FLAGS_predicted_conf_path, FLAGS_gt_path, "",
           CropName(e.crop), D1RuleName(e.d1_rule), e.min_depth, e.max_depth, FLAGS_kitti_focal,
           FLAGS_kitti_baseline, e.split == EvalSplit::kEigen ? FLAGS_velodyne_depth : "", e.steps, e.seed};
  return s;
}

// A stack whose image count matches the list, as monodepth pairs line i with prediction i.
kitti::NpyFloatStack LoadStack(const std::string& path, const std::string& what, std::size_t expected,
                               const std::string& list) {
  kitti::NpyFloatStack stack = kitti::ReadNpyFloatStack(path);
  if (static_cast<std::size_t>(stack.count) != expected) {
    throw InputError(what + " '" + path + "': " + std::to_string(stack.count) + " images, but the test list '" + list +
                     "' has " + std::to_string(expected));
  }
  CheckStackFinite(stack, what, path);
  return stack;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!(out << text)) throw std::runtime_error("cannot write '" + path + "'");
}

int Run() {
  Setup s = ValidateFlags();
  const std::vector<TestFrame> frames = ListTestFrames(s.test_set);
  s.run.list = TestListSource(s.test_set);
  const kitti::NpyFloatStack predictions =
      LoadStack(FLAGS_predicted_disp_path, "predictions", frames.size(), s.run.list);
  const bool with_confidence = !FLAGS_predicted_conf_path.empty();
  const kitti::NpyFloatStack confidence =
      with_confidence ? LoadStack(FLAGS_predicted_conf_path, "confidence", frames.size(), s.run.list)
                      : kitti::NpyFloatStack();
  std::filesystem::create_directories(FLAGS_out);
  std::printf("evaluate_kitti: split %s, %zu test images from %s, predictions %dx%d\n", FLAGS_split.c_str(),
              frames.size(), s.run.list.c_str(), predictions.width, predictions.height);

  GroundTruthLoader loader(s.test_set);
  std::vector<ImageEvaluation> results;
  std::string csv;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const TestGroundTruth gt = loader.Load(frames[i]);
    const Image conf = with_confidence ? confidence.Slice(static_cast<int>(i)) : Image();
    results.push_back(EvaluateTestImage(gt, predictions.Slice(static_cast<int>(i)), with_confidence ? &conf : nullptr,
                                        s.evaluation, i, frames[i].name));
    if (i == 0) csv = PerImageCsvHeader(with_confidence, results.back().has_d1);
    csv += PerImageCsvRow(i, frames[i].name, results.back());
    const std::size_t done = i + 1;
    if (done == frames.size() || done % 50 == 0) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("  %zu / %zu images, %.1f s, ETA %.1f s\n", done, frames.size(), seconds,
                  seconds / done * (frames.size() - done));
      std::fflush(stdout);
    }
  }
  const EvaluationSummary summary = SummariseEvaluations(results);
  std::printf("%s", FormatResultsTable(summary).c_str());
  if (with_confidence) std::printf("%s", FormatConfidenceTable(summary).c_str());
  WriteText(FLAGS_out + "/metrics.json", MetricsJson(s.run, summary));
  WriteText(FLAGS_out + "/per_image.csv", csv);
  std::string written = "metrics.json, per_image.csv";
  if (with_confidence) {
    WriteText(FLAGS_out + "/sparsification.csv", SparsificationCsv(summary));
    WriteSparsificationPlot(FLAGS_out + "/sparsification.png", summary);
    written += ", sparsification.csv, sparsification.png";
  }
  std::printf("wrote %s in %s\n", written.c_str(), FLAGS_out.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage(
      "evaluate predicted disparities: --split eigen|kitti|dense --predicted_disp_path P.npy --gt_path DIR");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (argc > 1) {
    std::fprintf(stderr, "evaluate_kitti: error: unexpected argument '%s'\n", argv[1]);
    return 1;
  }
  try {
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate_kitti: error: %s\n", e.what());
    return 1;
  }
}
