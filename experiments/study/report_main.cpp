// The study's report (issue 13): reads what the study's stages wrote under --study_dir and
// writes <study_dir>/report.md with the depth, jitter, confidence, stereo-reference and
// loss-landscape tables, links to the figures, and the hand-written reading (--reading).
//
//   study_report --study_dir results/study --runs_file experiments/study/runs.txt
//                --aloe_stats results/loss_landscape/stats.json [--reading R.md]
//
// Every number is read from a file a committed program wrote: evaluate_kitti's metrics.json
// under eval/<run>/<protocol>/, loss_landscape's stats.json, train's log.csv. A cell of a run
// with two seeds is "mean ± s", s = half the difference of the two seeds (the spread).
//
// flags -> read the runs and their files -> tables -> write.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "src/io/json_reader.h"
#include "src/io/stereo_pair.h"

DEFINE_string(study_dir, "results/study", "The study's output folder (runs/, eval/, landscape/, ...).");
DEFINE_string(runs_file, "experiments/study/runs.txt", "The study's runs: name, loss, world, seed per line.");
DEFINE_string(aloe_stats, "results/loss_landscape/stats.json", "loss_landscape --stats on Aloe, for comparison.");
DEFINE_string(reading, "", "Optional Markdown file: the reading of the numbers, appended as its own section.");
DEFINE_string(conf, "", "The .conf the study ran with, quoted in the set-up section.");

namespace zdepth {
namespace {

namespace fs = std::filesystem;

struct StudyRun {
  std::string name, loss, world;
  int seed = 0;
};

struct Group {  // the seeds of one (loss, world)
  std::string loss, world;
  std::vector<std::string> runs;
};

std::vector<StudyRun> ReadRuns(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read '" + path + "'");
  std::vector<StudyRun> runs;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    StudyRun r;
    if (!(fields >> r.name >> r.loss >> r.world >> r.seed)) throw InputError("'" + path + "': bad line '" + line + "'");
    runs.push_back(r);
  }
  return runs;
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

class Study {
 public:
  explicit Study(std::string dir) : dir_(std::move(dir)) {}

  // The metrics.json of run/protocol, or null when that evaluation does not exist.
  const JsonValue* Metrics(const std::string& run, const std::string& protocol) {
    const std::string key = run + "/" + protocol;
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      const std::string path = dir_ + "/eval/" + key + "/metrics.json";
      it = cache_.emplace(key, fs::exists(path) ? ReadJsonFile(path) : JsonValue()).first;
    }
    return it->second.type == JsonValue::Type::kObject ? &it->second : nullptr;
  }
  double Value(const std::string& run, const std::string& protocol, const std::string& key) {
    const JsonValue* m = Metrics(run, protocol);
    return m != nullptr ? m->NumberAt(key) : std::nan("");
  }
  // "mean ± spread" over the runs that have the value; "-" when none has it.
  std::string Cell(const std::vector<std::string>& runs, const std::string& protocol, const std::string& key,
                   int digits) {
    std::vector<double> v;
    for (const std::string& r : runs) {
      const double x = Value(r, protocol, key);
      if (std::isfinite(x)) v.push_back(x);
    }
    if (v.empty()) return "-";
    if (v.size() == 1) return Fixed(v[0], digits);
    const double mean = (v.front() + v.back()) / 2.0, spread = std::abs(v.front() - v.back()) / 2.0;
    return Fixed(mean, digits) + " ± " + Fixed(spread, digits);
  }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::map<std::string, JsonValue> cache_;
};

struct Column {
  std::string title, key;
  int digits;
};

const std::vector<Column> kDepthColumns = {{"abs_rel", "abs_rel", 3}, {"sq_rel", "sq_rel", 3}, {"rms", "rms", 3},
                                           {"log_rms", "log_rms", 3}, {"a1", "a1", 3},         {"a2", "a2", 3},
                                           {"a3", "a3", 3}};

struct Row {
  std::string label;
  std::vector<std::string> runs;
};

void Table(std::ostream& out, Study& study, const std::vector<Row>& rows, const std::string& protocol,
           const std::vector<Column>& columns) {
  out << "| method |";
  for (const Column& c : columns) out << " " << c.title << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < columns.size(); ++i) out << "---:|";
  out << "\n";
  for (const Row& r : rows) {
    out << "| " << r.label << " |";
    for (const Column& c : columns) out << " " << study.Cell(r.runs, protocol, c.key, c.digits) << " |";
    out << "\n";
  }
  out << "\n";
}

std::vector<Group> Groups(const std::vector<StudyRun>& runs) {
  std::vector<Group> groups;
  for (const StudyRun& r : runs) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const Group& g) { return g.loss == r.loss && g.world == r.world; });
    if (it == groups.end()) {
      groups.push_back({r.loss, r.world, {}});
      it = groups.end() - 1;
    }
    it->runs.push_back(r.name);
  }
  return groups;
}

std::string GroupLabel(const Group& g, Study& study) {
  int evaluated = 0;
  for (const std::string& r : g.runs) evaluated += study.Metrics(r, "dense") != nullptr;
  return "`" + g.loss + "`" + (evaluated > 1 ? " (" + std::to_string(evaluated) + " seeds)" : "");
}

// Median step seconds (batch / images_per_s over the logged steps after the first), the
// last step, and the wall time of a run.
struct RunTiming {
  double median_step = std::nan(""), wall_seconds = 0.0;
  long last_step = 0;
  int batch = 4;
  bool done = false;
};

RunTiming Timing(const std::string& run_dir) {
  RunTiming t;
  t.done = fs::exists(run_dir + "/done");
  std::ifstream log(run_dir + "/log.csv");
  std::string line;
  std::getline(log, line);  // header
  std::vector<double> steps;
  while (std::getline(log, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) f.push_back(cell);
    if (f.size() < 12) continue;
    t.last_step = std::stol(f[0]);
    const double ips = std::stod(f[10]);
    if (t.last_step > 1 && ips > 0.0) steps.push_back(t.batch / ips);
  }
  if (!steps.empty()) {
    std::sort(steps.begin(), steps.end());
    t.median_step = steps[steps.size() / 2];
  }
  std::ifstream wall(run_dir + "/wall_seconds");
  double piece;
  while (wall >> piece) t.wall_seconds += piece;
  return t;
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

void SetupSection(std::ostream& out, const std::vector<StudyRun>& runs, const std::string& dir) {
  out << "## Set-up\n\n";
  if (!FLAGS_conf.empty()) {
    out << "The study's configuration (`" << FLAGS_conf << "`):\n\n```\n";
    std::ifstream conf(FLAGS_conf);
    std::string line;
    while (std::getline(conf, line))
      if (!line.empty() && line[0] != '#') out << line << "\n";
    out << "```\n\n";
  }
  out << "Every run shares the data, the seed of the world, the network, the input size, the batch, the "
         "schedule and the step budget; only `--loss`, the world (default or strong jitter) and `--seed` "
         "change. Timings were measured on this machine (CPU: " << CpuModel() << "), two runs side by side.\n\n"
      << "| run | loss | world | seed | steps | images seen | median step s | wall min | curves |\n"
      << "|---|---|---|---:|---:|---:|---:|---:|---|\n";
  for (const StudyRun& r : runs) {
    const RunTiming t = Timing(dir + "/runs/" + r.name);
    const bool started = fs::exists(dir + "/runs/" + r.name + "/log.csv");
    out << "| " << r.name << " | " << r.loss << " | " << r.world << " | " << r.seed << " | " << t.last_step
        << (t.done ? "" : started ? " (unfinished)" : " (not run)") << " | " << t.last_step * t.batch << " | " << Fixed(t.median_step, 2)
        << " | " << Fixed(t.wall_seconds / 60.0, 1) << " | [curves](runs/" << r.name << "/curves.png) |\n";
  }
  out << "\n";
}

void DepthSection(std::ostream& out, Study& study, const std::vector<Group>& groups) {
  std::vector<Row> rows = {{"untrained network", {"untrained"}}, {"constant: training-set median depth", {"median_depth"}}};
  for (const Group& g : groups)
    if (g.world == "default") rows.push_back({GroupLabel(g, study), g.runs});
  out << "## Depth (default world)\n\n"
         "The shape of the paper's Table 1. Lower is better for abs_rel, sq_rel, rms, log_rms and D1-all; "
         "higher for a1-a3 (delta < 1.25^k).\n\n";
  out << "### Eigen-style: velodyne GT, Garg crop, cap 80 m (`eigen80`)\n\n";
  Table(out, study, rows, "eigen80", kDepthColumns);
  out << "### Eigen-style, cap 50 m (`eigen50`)\n\n";
  Table(out, study, rows, "eigen50", kDepthColumns);
  out << "### Dense GT of the world, cap 80 m, no crop (`dense`)\n\n";
  std::vector<Column> dense = kDepthColumns;
  dense.push_back({"D1-all %", "d1_all", 2});
  Table(out, study, rows, "dense", dense);
  out << "### KITTI 2015 split: disp_noc_0, D1-all with `--d1_rule monodepth` (`kitti`)\n\n";
  Table(out, study, rows, "kitti", {{"D1-all %", "d1_all", 2}, {"abs_rel", "abs_rel", 3}, {"rms", "rms", 3},
                                    {"a1", "a1", 3}});
}

void JitterSection(std::ostream& out, Study& study, const std::vector<Group>& groups) {
  out << "## Photometric jitter between the cameras\n\n"
         "The same losses on the default world (right camera gain ±6 %, bias ±0.01, gamma ±5 % per drive) "
         "and on the strong-jitter world (x5: ±30 %, ±0.05, ±25 %), same geometry, trained and tested on "
         "their own world. Only seed 1 exists for the strong world; the default rows use seed 1 too.\n\n";
  std::vector<Row> rows;
  for (const Group& g : groups) {
    if (g.world != "strong") continue;
    for (const Group& d : groups)
      if (d.world == "default" && d.loss == g.loss) rows.push_back({"`" + g.loss + "`, default world", {d.runs[0]}});
    rows.push_back({"`" + g.loss + "`, strong jitter", g.runs});
  }
  out << "Eigen-style, cap 80 m:\n\n";
  Table(out, study, rows, "eigen80", {{"abs_rel", "abs_rel", 3}, {"rms", "rms", 3}, {"a1", "a1", 3}});
  out << "KITTI 2015 split:\n\n";
  Table(out, study, rows, "kitti", {{"D1-all %", "d1_all", 2}});
}

void ConfidenceSection(std::ostream& out, Study& study, const std::vector<Group>& groups) {
  out << "## Confidence (dense GT, cap 80 m)\n\n"
         "Sparsification (Poggi et al.): remove pixels in order of increasing confidence, 5 % at a time. "
         "AUSE = area between the curve and the oracle's (lower is better); AURG = area between the random "
         "order and the curve (higher is better); D1 AUC = area under the D1 rate of the kept pixels against "
         "their density (lower is better; the optimal order's AUC is given for scale). (a) ConfidenceNet, "
         "monocular, the paper's contribution; (b) 1 - L_PM computed with the right image and the predicted "
         "disparity, the quantity ConfidenceNet learns (a stereo quantity); (c) a uniform random order.\n\n";
  const std::vector<Column> columns = {{"AUSE abs_rel", "confidence.abs_rel.ause", 4},
                                       {"AURG abs_rel", "confidence.abs_rel.aurg", 4},
                                       {"AUSE rmse", "confidence.rmse.ause", 3},
                                       {"AURG rmse", "confidence.rmse.aurg", 3},
                                       {"AUSE a1", "confidence.a1.ause", 4},
                                       {"AURG a1", "confidence.a1.aurg", 4},
                                       {"D1 AUC", "confidence.d1.auc", 4},
                                       {"optimal D1 AUC", "confidence.d1.optimal_auc", 4}};
  for (const Group& g : groups) {
    if (g.loss != "zncc") continue;
    out << "### `zncc`, " << g.world << " world" << (g.runs.size() > 1 ? " (mean ± spread of the seeds)" : "")
        << "\n\n";
    out << "| confidence |";
    for (const Column& c : columns) out << " " << c.title << " |";
    out << "\n|---|";
    for (std::size_t i = 0; i < columns.size(); ++i) out << "---:|";
    out << "\n";
    for (const auto& [protocol, label] : std::vector<std::pair<std::string, std::string>>{
             {"conf_net", "(a) ConfidenceNet"}, {"conf_pm", "(b) 1 - L_PM (stereo)"}, {"conf_random", "(c) random"}}) {
      out << "| " << label << " |";
      for (const Column& c : columns) out << " " << study.Cell(g.runs, protocol, c.key, c.digits) << " |";
      out << "\n";
    }
    out << "\nSparsification plots of " << g.runs[0] << ": [ConfidenceNet](eval/" << g.runs[0]
        << "/conf_net/sparsification.png), [1 - L_PM](eval/" << g.runs[0] << "/conf_pm/sparsification.png), [random](eval/"
        << g.runs[0] << "/conf_random/sparsification.png).\n\n";
  }
}

void StereoSection(std::ostream& out, Study& study, const std::vector<Group>& groups) {
  const JsonValue* opt = study.Metrics("optimizer", "kitti");
  out << "## Stereo reference: the per-image Ceres optimiser of Eq. 2\n\n";
  if (opt == nullptr) {
    out << "Not run yet.\n\n";
    return;
  }
  out << "`optimize_disparity` (defaults, image scale 0.5) on " << Fixed(opt->NumberAt("images"), 0)
      << " KITTI 2015 frames of the default world (the `kitti` protocol's frames), beside the networks. It "
         "sees both images at test time, so it is an upper reference, not a competitor.\n\n";
  std::vector<Row> rows = {{"per-image Ceres optimiser (stereo)", {"optimizer"}},
                           {"untrained network", {"untrained"}},
                           {"constant: training-set median depth", {"median_depth"}}};
  for (const Group& g : groups)
    if (g.world == "default") rows.push_back({GroupLabel(g, study), g.runs});
  Table(out, study, rows, "kitti",
        {{"D1-all %", "d1_all", 2}, {"abs_rel", "abs_rel", 3}, {"rms", "rms", 3}, {"a1", "a1", 3}});
}

void LandscapeSection(std::ostream& out, const std::string& dir) {
  out << "## Loss landscape on the world's KITTI 2015 pairs (exact GT) beside Aloe\n\n";
  const std::string kitti = dir + "/landscape/stats.json", kitti1 = dir + "/landscape/step_1px/stats.json";
  if (!fs::exists(kitti) || !fs::exists(FLAGS_aloe_stats)) {
    out << "Not run yet.\n\n";
    return;
  }
  const JsonValue world = ReadJsonFile(kitti), aloe = ReadJsonFile(FLAGS_aloe_stats);
  const JsonValue world1 = fs::exists(kitti1) ? ReadJsonFile(kitti1) : JsonValue();
  const std::string aloe1_path = fs::path(FLAGS_aloe_stats).parent_path().string() + "/step_1px/stats.json";
  const JsonValue aloe1 = fs::exists(aloe1_path) ? ReadJsonFile(aloe1_path) : JsonValue();
  out << "`loss_landscape --stats` ([summary](landscape/summary.md)): share of pixels whose global minimum over "
         "the sweep lies within 1 px of the GT (`<=1px`), by texture tertile, and the mean number of local "
         "minima per curve at sweep steps 0.25 and 1 px. Aloe: results/loss_landscape/.\n\n"
      << "| loss | <=1px Aloe | <=1px world | world low / mid / high texture | Aloe low / mid / high | minima "
         "0.25 px Aloe / world | minima 1 px Aloe / world |\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string loss : {"l1", "zncc5", "zncc7", "zncc9", "zncc11", "zncc_ms"}) {
    const std::string p = "losses." + loss + ".";
    auto tert = [&](const JsonValue& v) {
      return Fixed(v.NumberAt(p + "by_texture.low.argmin_within_1px"), 3) + " / " +
             Fixed(v.NumberAt(p + "by_texture.mid.argmin_within_1px"), 3) + " / " +
             Fixed(v.NumberAt(p + "by_texture.high.argmin_within_1px"), 3);
    };
    out << "| " << loss << " | " << Fixed(aloe.NumberAt(p + "argmin_within_1px"), 3) << " | "
        << Fixed(world.NumberAt(p + "argmin_within_1px"), 3) << " | " << tert(world) << " | " << tert(aloe) << " | "
        << Fixed(aloe.NumberAt(p + "mean_local_minima"), 1) << " / " << Fixed(world.NumberAt(p + "mean_local_minima"), 1)
        << " | " << Fixed(aloe1.NumberAt(p + "mean_local_minima"), 1) << " / "
        << Fixed(world1.NumberAt(p + "mean_local_minima"), 1) << " |\n";
  }
  out << "\n";
}

// The table of uniform_disparity_loss's summary.md, copied as it is.
void StartSection(std::ostream& out, const std::string& dir) {
  out << "## Where training starts: the loss of uniform disparity fields\n\n";
  std::ifstream summary(dir + "/uniform_disparity_loss/summary.md");
  if (!summary) {
    out << "Not run yet.\n\n";
    return;
  }
  out << "`uniform_disparity_loss` ([summary](uniform_disparity_loss/summary.md)): each loss's L_total of the "
         "field d = c everywhere (both views), averaged over the world's KITTI 2015 pairs at the network's input "
         "size, against that of the GT field. The untrained net outputs ~0.15 of the width everywhere; a positive "
         "slope there means the first gradient steps lower the disparity, towards the GT.\n\n";
  std::string line;
  while (std::getline(summary, line))
    if (!line.empty() && line[0] == '|') out << line << "\n";
  out << "\n![uniform disparity profile](uniform_disparity_loss/profile.png)\n\n";
}

void FiguresSection(std::ostream& out, const std::string& dir) {
  out << "## Figures\n\n";
  if (fs::exists(dir + "/confidence_figure.png"))
    out << "Test frames of the default world: input, GT, the `zncc` and `ssim_l1` depths, the ZNCC loss L_PM of "
           "the `zncc` net, its ConfidenceNet output and the overlay (the paper's confidence figure):\n\n"
           "![confidence figure](confidence_figure.png)\n\n";
  out << "Training curves: the links in the set-up table (`runs/<run>/curves.png`).\n\n";
}

int Main() {
  const std::vector<StudyRun> runs = ReadRuns(FLAGS_runs_file);
  if (!fs::is_directory(FLAGS_study_dir)) throw InputError("--study_dir '" + FLAGS_study_dir + "' is not a folder");
  Study study(FLAGS_study_dir);
  const std::vector<Group> groups = Groups(runs);
  std::ostringstream out;
  out << "# The study: ZNCC against L1 and SSIM+L1, and the confidence\n\n"
      << "Made by `build/experiments/study_report --study_dir " << FLAGS_study_dir << " --runs_file "
      << FLAGS_runs_file << " --aloe_stats " << FLAGS_aloe_stats << (FLAGS_conf.empty() ? "" : " --conf " + FLAGS_conf)
      << (FLAGS_reading.empty() ? "" : " --reading " + FLAGS_reading)
      << "` from the files of `experiments/study/study.sh` (scripts/reproduce.sh). The predictions behind "
         "every depth and confidence number are in `predictions/<run>/`; rerun `evaluate_kitti` on them with "
         "the protocol of `eval/<run>/<protocol>/metrics.json` to check any cell.\n\n";
  if (!FLAGS_reading.empty()) {
    std::ifstream reading(FLAGS_reading);
    if (!reading) throw InputError("cannot read --reading '" + FLAGS_reading + "'");
    out << reading.rdbuf() << "\n";
  }
  SetupSection(out, runs, FLAGS_study_dir);
  DepthSection(out, study, groups);
  JitterSection(out, study, groups);
  ConfidenceSection(out, study, groups);
  StereoSection(out, study, groups);
  LandscapeSection(out, FLAGS_study_dir);
  StartSection(out, FLAGS_study_dir);
  FiguresSection(out, FLAGS_study_dir);
  const std::string path = FLAGS_study_dir + "/report.md";
  std::ofstream file(path);
  file << out.str();
  if (!file) throw InputError("cannot write '" + path + "'");
  std::printf("study_report: wrote %s\n", path.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("Writes the study's report.md from its evaluation files.");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    if (argc > 1) throw zdepth::InputError(std::string("unexpected argument '") + argv[1] + "'");
    return zdepth::Main();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "study_report: error: %s\n", e.what());
  }
  return 1;
}
