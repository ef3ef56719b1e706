// The one-page summary of experiments/quick/run.sh (issue 26): reads what the pipeline's
// programs wrote under --dir and writes <dir>/summary.md with every number, the file it comes
// from and the pictures.
//
//   quick_summary --dir results/quick --steps 3000 --world data/synthetic_kitti
//
// flags -> read -> tables -> write.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "experiments/study/markdown_table.h"
#include "experiments/study/seed_statistics.h"
#include "experiments/study/study_files.h"
#include "src/io/json_reader.h"
#include "src/io/stereo_pair.h"

DEFINE_string(dir, "results/quick", "The pipeline's output folder.");
DEFINE_int32(steps, 3000, "Training steps of the run (for the text).");
DEFINE_string(world, "data/synthetic_kitti", "The world the net was trained and tested on (for the text).");

namespace zdepth {
namespace {

namespace fs = std::filesystem;
using Align = MarkdownTable::Align;

JsonDocument Read(const std::string& relative) {
  const std::string path = FLAGS_dir + "/" + relative;
  if (!fs::exists(path)) throw InputError("'" + path + "' is missing: run experiments/quick/run.sh first");
  return ReadJsonFile(path);
}

std::string FirstFile(const std::string& relative_dir, const std::string& prefix, const std::string& ext) {
  const std::string dir = FLAGS_dir + "/" + relative_dir;
  std::vector<std::string> names;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string n = e.path().filename().string();
      if (n.rfind(prefix, 0) == 0 && e.path().extension() == ext) names.push_back(n);
    }
  std::sort(names.begin(), names.end());
  return names.empty() ? "" : relative_dir + "/" + names[0];
}

void Landscape(std::ostream& out) {
  const JsonDocument s = Read("landscape/stats.json");
  out << "## 1. The loss landscape of Aloe\n\n"
      << "`loss_landscape --stats` on the shipped Middlebury Aloe pair at half size, "
      << Fixed(s.NumberAt("pixels"), 0) << " pixels with GT ([stats](landscape/summary.md)): the share of pixels whose "
         "per-pixel loss has its global minimum within 1 px of the GT disparity.\n\n";
  MarkdownTable t({{"loss", Align::kLeft}, {"minimum within 1 px", Align::kRight}, {"within 2 px", Align::kRight}});
  for (const auto& [key, label] : std::vector<std::pair<std::string, std::string>>{
           {"l1", "L1 (Eq. 5)"}, {"zncc5", "ZNCC 5x5"}, {"zncc_ms", "multi-scale ZNCC 5, 5, 7, 9 (the paper's)"}}) {
    t.AddRow({label, Fixed(100.0 * s.NumberAt("losses." + key + ".argmin_within_1px"), 1) + " %",
              Fixed(100.0 * s.NumberAt("losses." + key + ".argmin_within_2px"), 1) + " %"});
  }
  t.Write(out);
  const std::string curve = FirstFile("landscape", "curve_", ".png");
  if (!curve.empty()) out << "![a loss curve](" << curve << ")\n\n";
}

void Solve(std::ostream& out) {
  const JsonDocument s = Read("optimize_disparity/summary.json");
  out << "## 2. Eq. 2 minimised per image with Ceres on Aloe\n\n"
      << "`optimize_disparity` (coarse to fine, L-BFGS; [summary](optimize_disparity/summary.md)) against OpenCV's "
         "matchers on the same pair, all GT-valid pixels:\n\n";
  MarkdownTable t({{"method", Align::kLeft},
                   {"bad2 %", Align::kRight},
                   {"bad4 %", Align::kRight},
                   {"avgerr px", Align::kRight},
                   {"density", Align::kRight}});
  for (const auto& [key, label] : std::vector<std::pair<std::string, std::string>>{
           {"ceres", "ours (Ceres, Eq. 2)"}, {"sgbm", "OpenCV SGBM"}, {"sgbm_wls", "OpenCV SGBM + WLS"}, {"bm", "OpenCV BM"}}) {
    const std::string m = "methods." + key + ".all.";
    t.AddRow({label, Fixed(s.NumberAt(m + "bad2"), 2), Fixed(s.NumberAt(m + "bad4"), 2), Fixed(s.NumberAt(m + "avgerr"), 2),
              Fixed(s.NumberAt(m + "density"), 3)});
  }
  t.Write(out);
  out << "Errors of ours and of SGBM: ![ours](optimize_disparity/error_ceres.png) "
         "![SGBM](optimize_disparity/error_sgbm.png)\n\n";
}

void Network(std::ostream& out) {
  out << "## 3. The paper's network trained with the paper's loss\n\n"
      << "`train --net half --input_width 256 --input_height 128 --batch_size 4 --loss zncc --max_steps " << FLAGS_steps
      << "` on the synthetic world `" << FLAGS_world << "` (its training split; [log](train/log.csv), "
      << "[validation](train/val.csv), [curves](train/curves.png)), beside the same net untrained. Test: every 4th frame "
         "of the world's test drives.\n\n";
  MarkdownTable t({{"net", Align::kLeft},
                   {"eigen80 abs_rel", Align::kRight},
                   {"sq_rel", Align::kRight},
                   {"rms", Align::kRight},
                   {"a1", Align::kRight},
                   {"KITTI 2015 D1-all %", Align::kRight}});
  for (const auto& [run, label] : std::vector<std::pair<std::string, std::string>>{
           {"untrained", "untrained"}, {"train", "zncc, " + std::to_string(FLAGS_steps) + " steps"}}) {
    const JsonDocument e = Read("eval/" + run + "/eigen80/metrics.json"), k = Read("eval/" + run + "/kitti/metrics.json");
    t.AddRow({label, Fixed(e.NumberAt("abs_rel"), 3), Fixed(e.NumberAt("sq_rel"), 3), Fixed(e.NumberAt("rms"), 3),
              Fixed(e.NumberAt("a1"), 3), Fixed(k.NumberAt("d1_all"), 2)});
  }
  t.Write(out);
  out << "Eigen-style: velodyne GT, Garg crop, cap 80 m (`eval/<net>/eigen80/`); D1-all on the world's KITTI 2015 "
         "frames with monodepth's rule (`eval/<net>/kitti/`).\n\n"
      << "**Confidence** (dense GT, cap 80 m; sparsification: AUSE lower is better, AURG higher is better):\n\n";
  MarkdownTable c({{"confidence of the trained net", Align::kLeft},
                   {"AUSE abs_rel", Align::kRight},
                   {"AURG abs_rel", Align::kRight},
                   {"D1 AUC", Align::kRight},
                   {"optimal D1 AUC", Align::kRight}});
  for (const auto& [protocol, label] : std::vector<std::pair<std::string, std::string>>{
           {"conf_net", "ConfidenceNet (monocular, Eq. 9)"}, {"conf_pm", "1 - L_PM with the right image (its target)"}}) {
    const JsonDocument m = Read("eval/train/" + protocol + "/metrics.json");
    c.AddRow({label, Fixed(m.NumberAt("confidence.abs_rel.ause"), 4), Fixed(m.NumberAt("confidence.abs_rel.aurg"), 4),
              Fixed(m.NumberAt("confidence.d1.auc"), 4), Fixed(m.NumberAt("confidence.d1.optimal_auc"), 4)});
  }
  c.Write(out);
  out << "![confidence figure](confidence_figure.png)\n\n"
         "*Per test frame: input, GT, the trained and the untrained net's disparity, the trained net's L_PM, "
         "its ConfidenceNet output and the overlay (`confidence_figure`).*\n\n";
}

void Timings(std::ostream& out) {
  out << "## Time\n\nOn " << CpuDescription() << ", " << std::thread::hardware_concurrency() << " cores "
      << "(`timings.tsv`; the build is not included):\n\n";
  const CsvTable t = ReadCsv(FLAGS_dir + "/timings.tsv", '\t');
  MarkdownTable table({{"stage", Align::kLeft}, {"seconds", Align::kRight}});
  double total = 0.0;
  for (int r = 0; r < static_cast<int>(t.rows.size()); ++r) {
    const double s = t.Number(r, 1);
    total += std::isfinite(s) ? s : 0.0;
    table.AddRow({t.rows[r][0], Fixed(s, 0)});
  }
  table.AddRow({"all", Fixed(total, 0)});
  table.Write(out);
}

int Run(int argc, char** argv) {
  if (argc > 1) throw InputError(std::string("unexpected argument '") + argv[1] + "'");
  if (!fs::is_directory(FLAGS_dir)) throw InputError("--dir '" + FLAGS_dir + "' is not a folder");
  std::ostringstream out;
  out << "# The paper working, end to end\n\n"
      << "Made by `bash experiments/quick/run.sh` (`scripts/reproduce.sh`); every number below is read from the "
         "file named beside it by `quick_summary`.\n\n";
  Landscape(out);
  Solve(out);
  Network(out);
  Timings(out);
  const std::string path = FLAGS_dir + "/summary.md";
  std::ofstream file(path);
  file << out.str();
  if (!file) throw InputError("cannot write '" + path + "'");
  std::printf("quick_summary: wrote %s\n", path.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("the summary page of experiments/quick/run.sh");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    return zdepth::Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quick_summary: error: %s\n", e.what());
    return 1;
  }
}
