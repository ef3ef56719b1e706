// Do the study's nets resolve the poles? The share of the world's narrow-foreground GT pixels
// (poles, trunks, far cars: src/eval/narrow_foreground.h) where each run's test prediction
// stands out from its background by at least half the GT's step, and the share of D1 inliers.
//
//   narrow_foreground --gt_path data/synthetic_kitti --filenames_file results/study/lists/test_files.txt
//       --predictions_dir results/study/predictions --runs zncc_s1,l1_s1 --out results/study/narrow_foreground
//
// flags -> validate (list, every run's stack) -> score image by image -> report:
// <out>/summary.csv and summary.md (a row per run, pooled over the test images) and
// per_image.csv. Predictions are <predictions_dir>/<run>/test/disparities.npy (predict's
// layout; <run>/kitti2015/ with --split kitti), resized to the GT as evaluate_kitti does (src/eval/kitti_evaluation.h, step 1).

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "experiments/study/study_files.h"
#include "src/eval/kitti_evaluation.h"
#include "src/eval/kitti_test_set.h"
#include "src/eval/narrow_foreground.h"
#include "src/io/file_bytes.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"

DEFINE_string(split, "dense", "dense: the world's dense GT, <run>/test/; kitti: its KITTI 2015 disp_noc_0, <run>/kitti2015/.");
DEFINE_string(gt_path, "", "World root (dense) or its kitti2015 folder (kitti), as for evaluate_kitti.");
DEFINE_string(filenames_file, "", "monodepth list the runs predicted, '<left> <right>' per line.");
DEFINE_string(predictions_dir, "", "Folder of predict outputs: <run>/test/ or <run>/kitti2015/disparities.npy.");
DEFINE_string(runs, "", "Comma-separated runs in report order: a name under --predictions_dir, or label=folder "
                        "for a predict output elsewhere.");
DEFINE_int32(offset, 25, "o: px at the GT's width to each side; objects narrower than 2 o count.");
DEFINE_double(ratio, 1.5, "r: an object counts when its GT disparity exceeds r x its background's.");
DEFINE_string(out, "", "Output folder: summary.csv, summary.md, per_image.csv.");

namespace zdepth {
namespace {

struct RunStack {
  std::string name;
  kitti::NpyFloatStack disparities;
};

std::vector<RunStack> LoadRuns(std::size_t frames, const std::string& set) {
  std::vector<RunStack> runs;
  for (const std::string& entry : SplitCommaList(FLAGS_runs)) {
    const std::size_t eq = entry.find('=');
    if (eq == std::string::npos && FLAGS_predictions_dir.empty()) {
      throw InputError("run '" + entry + "' is a name, but no --predictions_dir holds it");
    }
    const std::string name = eq == std::string::npos ? entry : entry.substr(0, eq);
    const std::string folder = eq == std::string::npos ? FLAGS_predictions_dir + "/" + entry : entry.substr(eq + 1);
    const std::string path = folder + "/" + set + "/disparities.npy";
    if (!std::filesystem::exists(path)) throw InputError("run '" + name + "': no '" + path + "'");
    RunStack run{name, kitti::ReadNpyFloatStack(path)};
    if (static_cast<std::size_t>(run.disparities.count) != frames) {
      throw InputError("'" + path + "' has " + std::to_string(run.disparities.count) + " images, the list " +
                       std::to_string(frames));
    }
    CheckStackFinite(run.disparities, "predictions", path);
    runs.push_back(std::move(run));
  }
  if (runs.empty()) throw InputError("--runs names no run");
  return runs;
}

std::string Percent(double share) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * share);
  return b;
}

int Run() {
  if (FLAGS_gt_path.empty() || FLAGS_filenames_file.empty() || FLAGS_out.empty()) {
    throw InputError("need --gt_path, --filenames_file, --runs and --out");
  }
  const NarrowForegroundOptions options{FLAGS_offset, FLAGS_ratio};
  TestSetOptions test_set;
  test_set.split = ParseEvalSplit(FLAGS_split);
  if (test_set.split == EvalSplit::kEigen) throw InputError("--split eigen has sparse GT; use dense or kitti");
  test_set.gt_path = FLAGS_gt_path;
  test_set.filenames_file = FLAGS_filenames_file;
  const std::vector<TestFrame> frames = ListTestFrames(test_set);
  const std::vector<RunStack> runs = LoadRuns(frames.size(), test_set.split == EvalSplit::kDense ? "test" : "kitti2015");
  std::filesystem::create_directories(FLAGS_out);

  GroundTruthLoader loader(test_set);
  std::vector<NarrowForegroundScore> totals(runs.size());
  std::string per_image = "run,image,name,pixels,resolved,d1_inliers\n";
  std::size_t images_with_narrow = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const TestGroundTruth gt = loader.Load(frames[i]);
    const NarrowForeground narrow = FindNarrowForeground(gt.disparity, options);
    images_with_narrow += narrow.pixels > 0;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const Image p = DisparityInPixels(runs[r].disparities.Slice(static_cast<int>(i)), gt.disparity.width,
                                        gt.disparity.height);
      const NarrowForegroundScore s = ScoreNarrowForeground(narrow, gt.disparity, p);
      totals[r] += s;
      per_image += runs[r].name + "," + std::to_string(i) + "," + frames[i].name + "," + std::to_string(s.pixels) +
                   "," + std::to_string(s.resolved) + "," + std::to_string(s.d1_inliers) + "\n";
    }
  }
  std::string csv = "run,images,pixels,resolved,resolved_share,d1_inliers,d1_inlier_share\n";
  std::ostringstream md;
  md << "Narrow foreground: GT pixels at least " << FLAGS_ratio << " x nearer than the GT " << FLAGS_offset
     << " px to their left and to their right (objects narrower than " << 2 * FLAGS_offset
     << " px at the GT's width: poles, trunks, far cars; `src/eval/narrow_foreground.h`), " << totals[0].pixels
     << " pixels in " << images_with_narrow << " of the " << frames.size() << " frames of `" << FLAGS_filenames_file
     << "` (" << FLAGS_split << " GT), pooled. Resolved: the prediction at the pixel stands out from the prediction " << FLAGS_offset
     << " px to its sides by at least half the GT's step; a flat prediction, or one that paints the background "
        "over the object, resolves 0 %. D1 inliers: KITTI's D1 rule (monodepth's) against the GT.\n\n"
     << "| run | resolved % | D1 inliers % |\n|---|---:|---:|\n";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const NarrowForegroundScore& t = totals[r];
    csv += runs[r].name + "," + std::to_string(frames.size()) + "," + std::to_string(t.pixels) + "," +
           std::to_string(t.resolved) + "," + std::to_string(t.resolved_share()) + "," +
           std::to_string(t.d1_inliers) + "," + std::to_string(t.d1_inlier_share()) + "\n";
    md << "| " << runs[r].name << " | " << Percent(t.resolved_share()) << " | " << Percent(t.d1_inlier_share())
       << " |\n";
    std::printf("%-22s resolved %5s %%  D1 inliers %5s %%  of %zu pixels\n", runs[r].name.c_str(),
                Percent(t.resolved_share()).c_str(), Percent(t.d1_inlier_share()).c_str(), t.pixels);
  }
  WriteFileBytes(FLAGS_out + "/summary.csv", "summary", csv);
  WriteFileBytes(FLAGS_out + "/summary.md", "summary", md.str());
  WriteFileBytes(FLAGS_out + "/per_image.csv", "per-image scores", per_image);
  std::printf("narrow_foreground: wrote summary.csv, summary.md, per_image.csv in %s\n", FLAGS_out.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage(
      "narrow_foreground --gt_path WORLD --filenames_file LIST --predictions_dir DIR --runs a,b --out DIR");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (argc > 1) throw zdepth::InputError(std::string("unexpected argument '") + argv[1] + "'");
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "narrow_foreground: error: %s\n", e.what());
    return 1;
  }
}
