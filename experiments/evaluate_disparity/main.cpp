// Middlebury-style disparity metrics of one estimate against one ground truth, from PNG,
// PFM or .npy files (issue 12): the evaluator optimize_disparity uses
// (src/eval/disparity_metrics.h): bad 0.5 / 1 / 2 / 4 (%), avgerr, rms and A90 (px) and the
// density, over all GT-known pixels and over the non-occluded ones.
//
//   evaluate_disparity --pred disp.png --gt disp0GT.pfm
//   evaluate_disparity --pred disparities.npy --pred_unit width --gt gt.png --gt_scale 256 --out DIR
//
// flags -> validate -> read both maps -> evaluate -> table on stdout (+ <out>/metrics.json).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "src/eval/disparity_metrics.h"
#include "src/eval/disparity_metrics_json.h"
#include "src/io/disparity_file.h"
#include "src/io/json_writer.h"
#include "src/io/stereo_pair.h"

DEFINE_string(pred, "", "Estimated left disparity: .png (8/16-bit), .pfm or .npy ((H, W) or (1, H, W)).");
DEFINE_string(gt, "", "Ground-truth left disparity, same formats; 0 (or inf in a PFM) = unknown.");
DEFINE_double(pred_scale, 0, "Stored value per pixel of disparity; 0 = by format (16-bit PNG 256, else 1).");
DEFINE_double(gt_scale, 0, "The same for --gt (Middlebury 8-bit GT: 1 or 4; KITTI: 256).");
DEFINE_string(pred_unit, "px", "px, or width: the estimate is a fraction of the image width (network output).");
DEFINE_string(out, "", "Optional folder for metrics.json.");

namespace zdepth {
namespace {

void PrintRow(const char* set, const DisparityMetrics& m) {
  std::printf("%8s %8.2f %8.2f %8.2f %8.2f %8.3f %8.3f %8.3f %8.3f %8zu\n", set, m.bad05, m.bad1, m.bad2, m.bad4,
              m.avgerr, m.rms, m.a90, m.density, m.evaluated);
}

int Run() {
  if (FLAGS_pred.empty() || FLAGS_gt.empty()) throw InputError("give --pred and --gt");
  if (FLAGS_pred_unit != "px" && FLAGS_pred_unit != "width") {
    throw InputError("--pred_unit must be 'px' or 'width', not '" + FLAGS_pred_unit + "'");
  }
  Image pred = ReadDisparityFile(FLAGS_pred, FLAGS_pred_scale, "estimate");
  const Image gt = ReadDisparityFile(FLAGS_gt, FLAGS_gt_scale, "ground truth");
  if (pred.width != gt.width || pred.height != gt.height) {
    throw InputError("estimate '" + FLAGS_pred + "': size " + std::to_string(pred.width) + "x" +
                     std::to_string(pred.height) + " differs from the ground truth's " + std::to_string(gt.width) +
                     "x" + std::to_string(gt.height));
  }
  if (CountValidGt(gt) == 0) throw InputError("ground truth '" + FLAGS_gt + "': no pixel has a known disparity");
  if (FLAGS_pred_unit == "width")
    for (float& v : pred.data) v *= static_cast<float>(pred.width);
  const DisparityEvaluation e = EvaluateAgainstGt(pred, gt);
  std::printf("%8s %8s %8s %8s %8s %8s %8s %8s %8s %8s\n", "set", "bad0.5", "bad1", "bad2", "bad4", "avgerr", "rms",
              "A90", "density", "pixels");
  PrintRow("all", e.all);
  if (e.nonocc.evaluated > 0) PrintRow("nonocc", e.nonocc);
  if (!FLAGS_out.empty()) {
    std::filesystem::create_directories(FLAGS_out);
    const std::string path = FLAGS_out + "/metrics.json";
    // "pred", "gt", then "all" and "nonocc" (null without a non-occluded pixel) as every
    // program writes DisparityMetrics (src/eval/disparity_metrics_json.h).
    nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
    metrics["pred"] = FLAGS_pred;
    metrics["gt"] = FLAGS_gt;
    const nlohmann::ordered_json evaluation = e;
    metrics["all"] = evaluation.at("all");
    metrics["nonocc"] = evaluation.at("nonocc");
    WriteJsonFile(path, metrics);
    std::printf("wrote %s\n", path.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("Middlebury-style disparity metrics: --pred P --gt G [--gt_scale S]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (argc > 1) {
    std::fprintf(stderr, "evaluate_disparity: error: unexpected argument '%s'\n", argv[1]);
    return 1;
  }
  try {
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate_disparity: error: %s\n", e.what());
    return 1;
  }
}
