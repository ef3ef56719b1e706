// The study's report (issues 13 and 25): reads what the study's stages wrote under
// --study_dir and writes <study_dir>/report.md and <study_dir>/learning_curves.png.
//
//   study_report --study_dir results/study --runs_file experiments/study/runs.txt
//                --aloe_stats results/loss_landscape/stats.json [--conf C] [--reading R.md]
//
// Every number is read from a file a committed program wrote: evaluate_kitti's metrics.json
// and per_image.csv under eval/<run>/<protocol>/, train's log.csv and val.csv,
// train_runs.sh's provenance.tsv, loss_landscape's stats.json. A cell over seeds is
// "mean ± s", s the sample standard deviation (seed_statistics.h); a comparison is the
// paired bootstrap of paired_bootstrap.h, and its verdict follows from its interval alone.
//
// flags -> read the runs -> sections -> write.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "experiments/study/markdown_table.h"
#include "experiments/study/paired_bootstrap.h"
#include "experiments/study/seed_statistics.h"
#include "experiments/study/study_files.h"
#include "src/io/json_reader.h"
#include "src/io/stereo_pair.h"
#include "src/plot/line_plot.h"

DEFINE_string(study_dir, "results/study", "The study's output folder (runs/, eval/, landscape/, ...).");
DEFINE_string(runs_file, "experiments/study/runs.txt", "The study's runs: name, loss, world, seed per line.");
DEFINE_string(aloe_stats, "results/loss_landscape/stats.json", "loss_landscape --stats on Aloe, for comparison.");
DEFINE_string(reading, "", "Optional Markdown file: the reading of the numbers, placed after the title.");
DEFINE_string(conf, "", "The .conf the study ran with, quoted in the set-up section.");
DEFINE_int32(batch, 4, "Images per training step (the .conf's BATCH): images seen = steps x batch.");
DEFINE_int32(budget_every, 1000, "The ranking table's budgets: every this many steps, and the last.");
DEFINE_int32(replicates, 10000, "Bootstrap replicates of each paired comparison.");
DEFINE_string(title, "The study: ZNCC against L1 and SSIM+L1, and the confidence", "The report's heading.");
DEFINE_string(made_by, "experiments/study/study.sh", "The script whose files the report reads, named in its first line.");

namespace zdepth {
namespace {

namespace fs = std::filesystem;
using Align = MarkdownTable::Align;

const char* const kReference = "zncc";  // the loss every other one is compared against

// The runs of one (loss, world), by seed.
struct Group {
  std::string loss, world;
  std::map<int, std::string> runs;
  std::vector<std::string> Names() const {
    std::vector<std::string> v;
    for (const auto& [seed, name] : runs) v.push_back(name);
    return v;
  }
};

class Study {
 public:
  Study(std::string dir, const std::vector<StudyRun>& runs) : dir_(std::move(dir)) {
    for (const StudyRun& r : runs) {
      auto it = std::find_if(groups_.begin(), groups_.end(),
                             [&](const Group& g) { return g.loss == r.loss && g.world == r.world; });
      if (it == groups_.end()) {
        groups_.push_back({r.loss, r.world, {}});
        it = groups_.end() - 1;
      }
      it->runs[r.seed] = r.name;
    }
  }

  const std::string& dir() const { return dir_; }
  const std::vector<Group>& groups() const { return groups_; }
  const Group* Find(const std::string& loss, const std::string& world) const {
    for (const Group& g : groups_)
      if (g.loss == loss && g.world == world) return &g;
    return nullptr;
  }
  std::vector<std::string> Worlds() const {
    std::vector<std::string> w;
    for (const Group& g : groups_)
      if (std::find(w.begin(), w.end(), g.world) == w.end()) w.push_back(g.world);
    return w;
  }

  // metrics.json of run/protocol, or null when that evaluation does not exist.
  const JsonDocument* Metrics(const std::string& run, const std::string& protocol) {
    const std::string key = run + "/" + protocol;
    auto it = metrics_.find(key);
    if (it == metrics_.end()) {
      const std::string path = dir_ + "/eval/" + key + "/metrics.json";
      it = metrics_.emplace(key, fs::exists(path) ? ReadJsonFile(path) : JsonDocument()).first;
    }
    return it->second.is_object() ? &it->second : nullptr;
  }
  double Value(const std::string& run, const std::string& protocol, const std::string& key) {
    const JsonDocument* m = Metrics(run, protocol);
    return m != nullptr ? m->NumberAt(key) : std::nan("");
  }
  std::string Cell(const std::vector<std::string>& runs, const std::string& protocol, const std::string& key,
                   int digits) {
    std::vector<double> v;
    for (const std::string& r : runs) v.push_back(Value(r, protocol, key));
    return SeedCell(v, digits);
  }
  int Evaluated(const Group& g) {
    int n = 0;
    for (const auto& [seed, run] : g.runs) n += Metrics(run, "dense") != nullptr;
    return n;
  }

  // per_image.csv's column of run/protocol, by image name (cached).
  const std::map<std::string, double>& Images(const std::string& run, const std::string& protocol,
                                              const std::string& column) {
    const std::string key = run + "/" + protocol + "/" + column;
    auto it = images_.find(key);
    if (it == images_.end()) it = images_.emplace(key, PerImage(dir_, run, protocol, column)).first;
    return it->second;
  }

 private:
  std::string dir_;
  std::vector<Group> groups_;
  std::map<std::string, JsonDocument> metrics_;
  std::map<std::string, std::map<std::string, double>> images_;
};

// --- paired comparisons ------------------------------------------------------------------

// One term of a contrast: weight x (run's per-image value under protocol).
struct Term {
  double weight;
  std::string run, protocol;
};
// Per seed, the terms whose weighted sum is the per-image difference d[s][i].
using Contrast = std::vector<std::vector<Term>>;

// d[s][i] over the seeds whose every run is evaluated and the images every term has a
// finite value for; empty if no seed is or no image is shared.
std::vector<std::vector<double>> ContrastValues(Study& study, const Contrast& all_seeds, const std::string& column) {
  // A seed takes part when every one of its runs has the evaluation (unfinished runs do not).
  Contrast contrast;
  for (const std::vector<Term>& seed : all_seeds) {
    bool evaluated = true;
    for (const Term& t : seed) evaluated = evaluated && !study.Images(t.run, t.protocol, column).empty();
    if (evaluated) contrast.push_back(seed);
  }
  std::set<std::string> shared;
  bool first = true;
  for (const std::vector<Term>& seed : contrast)
    for (const Term& t : seed) {
      const std::map<std::string, double>& v = study.Images(t.run, t.protocol, column);
      std::set<std::string> names;
      for (const auto& [name, value] : v)
        if (std::isfinite(value)) names.insert(name);
      if (first) {
        shared = names;
        first = false;
      } else {
        std::set<std::string> both;
        std::set_intersection(shared.begin(), shared.end(), names.begin(), names.end(),
                              std::inserter(both, both.begin()));
        shared = both;
      }
    }
  std::vector<std::vector<double>> d;
  if (shared.empty()) return d;
  for (const std::vector<Term>& seed : contrast) {
    std::vector<double> row;
    for (const std::string& name : shared) {
      double v = 0.0;
      for (const Term& t : seed) v += t.weight * study.Images(t.run, t.protocol, column).at(name);
      row.push_back(v);
    }
    d.push_back(row);
  }
  return d;
}

struct Measure {
  std::string protocol, column, label;
  bool lower_is_better;
  int digits;
};

const std::vector<Measure> kDepthMeasures = {{"eigen80", "abs_rel", "eigen80 abs_rel", true, 4},
                                             {"dense", "abs_rel", "dense abs_rel", true, 4},
                                             {"kitti", "d1_all", "kitti D1-all %", true, 2}};

MarkdownTable ComparisonTable() {
  return MarkdownTable({{"comparison", Align::kLeft},
                        {"measure", Align::kLeft},
                        {"seeds x images", Align::kRight},
                        {"mean difference", Align::kRight},
                        {"95 % interval", Align::kRight},
                        {"share A better", Align::kRight},
                        {"A is", Align::kLeft}});
}

// One row of a comparison table, or nothing if an evaluation is missing.
void AddComparison(MarkdownTable* table, Study& study, const std::string& label, const Contrast& contrast,
                   const Measure& m) {
  if (contrast.empty()) return;
  const std::vector<std::vector<double>> d = ContrastValues(study, contrast, m.column);
  if (d.empty()) return;
  const PairedComparison c = PairedBootstrap(d, m.lower_is_better, FLAGS_replicates);
  table->AddRow({label, m.label, std::to_string(c.seeds) + " x " + std::to_string(c.images),
                 Fixed(c.mean, m.digits), "[" + Fixed(c.lo, m.digits) + ", " + Fixed(c.hi, m.digits) + "]",
                 Fixed(100.0 * c.share_a_better, 0) + " %", Verdict(c, m.lower_is_better)});
}

// A - B seed by seed, for the seeds both groups have.
Contrast GroupDifference(const Group& a, const Group& b, const std::string& protocol) {
  Contrast c;
  for (const auto& [seed, run] : a.runs) {
    const auto it = b.runs.find(seed);
    if (it != b.runs.end()) c.push_back({{1.0, run, protocol}, {-1.0, it->second, protocol}});
  }
  return c;
}

// (A_world - A_default) - (B_world - B_default), seed by seed; B null: A's change alone.
Contrast ChangeAcrossWorlds(const Group& a_world, const Group& a_default, const Group* b_world,
                            const Group* b_default, const std::string& protocol) {
  Contrast c;
  for (const auto& [seed, run] : a_world.runs) {
    const auto ad = a_default.runs.find(seed);
    if (ad == a_default.runs.end()) continue;
    std::vector<Term> terms = {{1.0, run, protocol}, {-1.0, ad->second, protocol}};
    if (b_world != nullptr) {
      const auto bw = b_world->runs.find(seed), bd = b_default->runs.find(seed);
      if (bw == b_world->runs.end() || bd == b_default->runs.end()) continue;
      terms.push_back({-1.0, bw->second, protocol});
      terms.push_back({1.0, bd->second, protocol});
    }
    c.push_back(terms);
  }
  return c;
}

// --- sections ------------------------------------------------------------------------------

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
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
  MarkdownTable table({{"run", Align::kLeft},
                       {"loss", Align::kLeft},
                       {"world", Align::kLeft},
                       {"seed", Align::kRight},
                       {"steps", Align::kRight},
                       {"images seen", Align::kRight},
                       {"median step s", Align::kRight},
                       {"wall min", Align::kRight},
                       {"commit", Align::kLeft},
                       {"train binary", Align::kLeft},
                       {"curves", Align::kLeft}});
  std::vector<std::string> cpus;
  for (const StudyRun& r : runs) {
    const RunHistory rec = ReadRunHistory(dir + "/runs/" + r.name, FLAGS_batch);
    for (const std::string& c : rec.cpus)
      if (std::find(cpus.begin(), cpus.end(), c) == cpus.end()) cpus.push_back(c);
    std::string steps = std::to_string(rec.last_step);
    if (!rec.done) steps += rec.started ? " (unfinished)" : " (not run)";
    std::string commit = rec.commits.empty() ? "-" : Join(rec.commits, ", ");
    if (rec.changed_source_files > 0) commit += " (+" + std::to_string(rec.changed_source_files) + " changed files)";
    table.AddRow({r.name, r.loss, r.world, std::to_string(r.seed), steps, std::to_string(rec.last_step * FLAGS_batch),
                  Fixed(rec.median_step_seconds, 3),
                  (rec.timed_pieces < rec.pieces ? ">= " : "") + Fixed(rec.wall_seconds / 60.0, 1), commit,
                  rec.binaries.empty() ? "-" : "`" + Join(rec.binaries, "`, `") + "`", rec.started ? "[curves](runs/" + r.name + "/curves.png)" : "-"});
  }
  out << "Every run shares the data, the seed of the world, the network, the input size, the batch, the "
         "schedule and the step budget; only `--loss`, the world and `--seed` change. Two runs trained side by "
         "side, one thread each. CPU: "
      << (cpus.empty() ? CpuDescription() : Join(cpus, "; ")) << ". The commit is the one each piece of a run "
      << "started at (`runs/<run>/provenance.tsv`), and the train binary the first 16 hex digits of the "
         "SHA-256 of the program it ran: pieces with the same hash ran the same code whatever their commit. "
         "The median step is over the logged steps after the first. The wall time is the sum over a run's pieces "
         "(train processes; a killed piece is timed to its last log line when its run resumes); '>=' marks a "
         "run with a piece that has no time (killed before train_runs.sh timed killed pieces), a lower "
         "bound.\n\n";
  table.Write(out);
}

struct CurveBand {
  std::vector<double> steps, mean, lo, hi;
};

// Mean, min and max over the seeds at every validation step that all of them reached.
CurveBand Band(const Study& study, const Group& g, const std::string& column) {
  std::map<long, std::vector<double>> at;
  int seeds = 0;
  for (const auto& [seed, run] : g.runs) {
    const std::vector<std::pair<long, double>> curve = ValidationCurve(study.dir() + "/runs/" + run, column);
    if (curve.empty()) continue;
    ++seeds;
    for (const auto& [step, v] : curve) at[step].push_back(v);
  }
  CurveBand b;
  for (const auto& [step, values] : at) {
    if (static_cast<int>(values.size()) < seeds) continue;
    b.steps.push_back(static_cast<double>(step));
    b.mean.push_back(SummarizeSeeds(values).mean);
    b.lo.push_back(*std::min_element(values.begin(), values.end()));
    b.hi.push_back(*std::max_element(values.begin(), values.end()));
  }
  return b;
}

cv::Scalar LossColour(const std::string& loss) {
  if (loss == "zncc") return SeriesColour(0);
  if (loss == "l1") return SeriesColour(1);
  return SeriesColour(2);
}

// One row of panels per world: validation abs_rel and D1-all against steps.
void WriteLearningCurves(Study& study, const std::string& path) {
  std::vector<cv::Mat> rows;
  for (const std::string& world : study.Worlds()) {
    std::vector<PlotPanel> panels;
    for (const auto& [column, title] : std::vector<std::pair<std::string, std::string>>{
             {"abs_rel", "validation abs_rel"}, {"d1_all", "validation D1-all %"}}) {
      PlotPanel p;
      p.title = title + ", " + world + " world";
      p.x_label = "training step";
      p.y_label = title;
      for (const Group& g : study.groups()) {
        if (g.world != world) continue;
        const CurveBand b = Band(study, g, column);
        if (b.steps.empty()) continue;
        const int seeds = static_cast<int>(g.runs.size());
        p.series.push_back({g.loss + (seeds > 1 ? " mean (" + std::to_string(seeds) + " seeds)" : " (1 seed)"), b.steps, b.mean,
                            LossColour(g.loss), 2, false});
        if (seeds > 1) {  // the envelope: along the minima, back along the maxima
          std::vector<double> x = b.steps, y = b.lo;
          x.insert(x.end(), b.steps.rbegin(), b.steps.rend());
          y.insert(y.end(), b.hi.rbegin(), b.hi.rend());
          p.series.push_back({g.loss + " seeds' range", x, y, LossColour(g.loss), 1, false});
        }
      }
      if (!p.series.empty()) panels.push_back(p);
    }
    if (!panels.empty()) rows.push_back(DrawPanelsSideBySide(panels, 640, 440));
  }
  if (rows.empty()) return;
  int width = 0;
  for (const cv::Mat& r : rows) width = std::max(width, r.cols);
  for (cv::Mat& r : rows)
    if (r.cols < width) cv::hconcat(r, cv::Mat(r.rows, width - r.cols, r.type(), cv::Scalar(255, 255, 255)), r);
  cv::Mat figure;
  cv::vconcat(rows, figure);
  if (!cv::imwrite(path, figure)) throw InputError("cannot write '" + path + "'");
}

void LearningCurvesSection(std::ostream& out, Study& study) {
  out << "## Learning curves\n\n";
  WriteLearningCurves(study, study.dir() + "/learning_curves.png");
  if (!fs::exists(study.dir() + "/learning_curves.png")) {
    out << "No validation rows yet.\n\n";
    return;
  }
  out << "Every run evaluates the world's 35 validation frames (dense GT, cap 80 m; abs_rel and D1-all with "
         "the test protocol's code, `src/training/validation.h`) every VAL_EVERY steps. Thick: the mean over the "
         "seeds; thin: the outline of their range (from the minima at each step back along the maxima).\n\n![learning curves](learning_curves.png)\n\n"
      << "The ranking at each budget (validation abs_rel, mean ± s over the seeds; the ranking orders the means "
         "and says nothing about significance, which the test-set intervals below give):\n\n";
  for (const std::string& world : study.Worlds()) {
    std::vector<const Group*> groups;
    for (const Group& g : study.groups())
      if (g.world == world) groups.push_back(&g);
    std::vector<MarkdownTable::Column> columns = {{"step", Align::kRight}};
    for (const Group* g : groups) columns.push_back({"`" + g->loss + "`", Align::kRight});
    columns.push_back({"ranking by mean", Align::kLeft});
    MarkdownTable table(columns);
    std::vector<std::map<long, std::vector<double>>> values(groups.size());
    std::set<long> steps;
    for (std::size_t k = 0; k < groups.size(); ++k)
      for (const auto& [seed, run] : groups[k]->runs)
        for (const auto& [step, v] : ValidationCurve(study.dir() + "/runs/" + run, "abs_rel")) {
          values[k][step].push_back(v);
          steps.insert(step);
        }
    if (steps.empty()) continue;
    const long last = *steps.rbegin();
    for (long step : steps) {
      if (step % FLAGS_budget_every != 0 && step != last) continue;
      std::vector<std::string> row = {std::to_string(step)};
      std::vector<std::pair<double, std::string>> order;
      for (std::size_t k = 0; k < groups.size(); ++k) {
        const std::vector<double>& v = values[k][step];
        row.push_back(SeedCell(v, 3) + (v.size() > 0 ? " (" + std::to_string(v.size()) + ")" : ""));
        if (!v.empty()) order.emplace_back(SummarizeSeeds(v).mean, groups[k]->loss);
      }
      std::sort(order.begin(), order.end());
      std::string ranking;
      for (const auto& [mean, loss] : order) ranking += (ranking.empty() ? "" : " < ") + loss;
      row.push_back(ranking);
      table.AddRow(row);
    }
    out << "**" << world << " world** (number of seeds in brackets):\n\n";
    table.Write(out);
  }
}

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

void MetricsTable(std::ostream& out, Study& study, const std::vector<Row>& rows, const std::string& protocol,
                  const std::vector<Column>& columns) {
  std::vector<MarkdownTable::Column> titles = {{"method", Align::kLeft}};
  for (const Column& c : columns) titles.push_back({c.title, Align::kRight});
  MarkdownTable table(titles);
  for (const Row& r : rows) {
    std::vector<std::string> cells = {r.label};
    for (const Column& c : columns) cells.push_back(study.Cell(r.runs, protocol, c.key, c.digits));
    table.AddRow(cells);
  }
  table.Write(out);
}

std::string GroupLabel(const Group& g, Study& study) {
  const int evaluated = study.Evaluated(g);
  return "`" + g.loss + "`" + (evaluated > 1 ? " (" + std::to_string(evaluated) + " seeds)" : "");
}

std::vector<Row> WorldRows(Study& study, const std::string& world, bool references) {
  std::vector<Row> rows;
  if (references) rows = {{"untrained network", {"untrained"}}, {"constant: training-set median depth", {"median_depth"}}};
  for (const Group& g : study.groups())
    if (g.world == world) rows.push_back({GroupLabel(g, study), g.Names()});
  return rows;
}

void DepthSection(std::ostream& out, Study& study) {
  const std::vector<Row> rows = WorldRows(study, "default", true);
  out << "## Depth (default world)\n\n"
         "The shape of the paper's Table 1, mean ± s over the seeds. Lower is better for abs_rel, sq_rel, rms, "
         "log_rms and D1-all; higher for a1-a3 (delta < 1.25^k).\n\n";
  out << "### Eigen-style: velodyne GT, Garg crop, cap 80 m (`eigen80`)\n\n";
  MetricsTable(out, study, rows, "eigen80", kDepthColumns);
  out << "### Eigen-style, cap 50 m (`eigen50`)\n\n";
  MetricsTable(out, study, rows, "eigen50", kDepthColumns);
  out << "### Dense GT of the world, cap 80 m, no crop (`dense`)\n\n";
  std::vector<Column> dense = kDepthColumns;
  dense.push_back({"D1-all %", "d1_all", 2});
  MetricsTable(out, study, rows, "dense", dense);
  out << "### KITTI 2015 split: disp_noc_0, D1-all with `--d1_rule monodepth` (`kitti`)\n\n";
  MetricsTable(out, study, rows, "kitti",
               {{"D1-all %", "d1_all", 2}, {"abs_rel", "abs_rel", 3}, {"rms", "rms", 3}, {"a1", "a1", 3}});
}

void ComparisonSection(std::ostream& out, Study& study) {
  out << "## Paired comparisons: `" << kReference << "` (A) against each other loss (B)\n\n"
      << "Per test image, A's value minus B's, seed against seed (seed k of A with seed k of B), pooled over the "
         "seeds; the mean and its bootstrap 95 % interval resampling images and seeds ("
      << FLAGS_replicates << " replicates, `experiments/study/paired_bootstrap.h`). A negative difference "
         "favours A (every measure here is lower-is-better). 'A is' follows from the interval alone: better or "
         "worse when it excludes 0, else no difference measured.\n\n";
  for (const std::string& world : study.Worlds()) {
    const Group* ref = study.Find(kReference, world);
    if (ref == nullptr) continue;
    MarkdownTable table = ComparisonTable();
    for (const Group& g : study.groups()) {
      if (g.world != world || g.loss == kReference) continue;
      for (const Measure& m : kDepthMeasures)
        AddComparison(&table, study, "`" + std::string(kReference) + "` - `" + g.loss + "`",
                      GroupDifference(*ref, g, m.protocol), m);
    }
    if (table.rows() == 0) continue;
    out << "**" << world << " world:**\n\n";
    table.Write(out);
  }
}

void CameraWorldSection(std::ostream& out, Study& study) {
  bool any = false;
  for (const Group& g : study.groups()) any |= g.world == "camera";
  if (!any) return;
  out << "## The real-camera world\n\n"
         "The same geometry, drives and frames as the default world, imaged by cameras that differ as real ones "
         "do (per-frame auto-exposure, vignetting, different tone curves, highlights on paint and glass; "
         "`src/world/camera_effects.h`; what each does to a GT-aligned pair: "
         "[results/camera_effects](../camera_effects/summary.md)). Each net is trained and tested on its own "
         "world; the test frames and their GT are the same in both.\n\n";
  std::vector<Row> rows;
  for (const Group& g : study.groups())
    rows.push_back({GroupLabel(g, study) + ", " + g.world, g.Names()});
  out << "Eigen-style, cap 80 m, and KITTI 2015 D1-all (mean ± s over the seeds):\n\n";
  MetricsTable(out, study, rows, "eigen80", {{"eigen80 abs_rel", "abs_rel", 3}, {"rms", "rms", 3}, {"a1", "a1", 3}});
  MetricsTable(out, study, rows, "kitti", {{"kitti D1-all %", "d1_all", 2}});
  out << "What the camera effects cost each loss (A = the loss on the camera world, B = the same loss and seed on "
         "the default world), and whether they cost `" << kReference << "` less than the others (the difference "
         "of those changes, a negative value: less for `" << kReference << "`):\n\n";
  MarkdownTable table = ComparisonTable();
  const Group* ref_cam = study.Find(kReference, "camera");
  const Group* ref_def = study.Find(kReference, "default");
  for (const Group& g : study.groups()) {
    if (g.world != "camera") continue;
    const Group* def = study.Find(g.loss, "default");
    if (def == nullptr) continue;
    for (const Measure& m : kDepthMeasures)
      AddComparison(&table, study, "`" + g.loss + "`: camera - default", ChangeAcrossWorlds(g, *def, nullptr, nullptr, m.protocol),
                    m);
  }
  if (ref_cam != nullptr && ref_def != nullptr)
    for (const Group& g : study.groups()) {
      if (g.world != "camera" || g.loss == kReference) continue;
      const Group* def = study.Find(g.loss, "default");
      if (def == nullptr) continue;
      for (const Measure& m : kDepthMeasures)
        AddComparison(&table, study, "change of `" + std::string(kReference) + "` - change of `" + g.loss + "`",
                      ChangeAcrossWorlds(*ref_cam, *ref_def, &g, def, m.protocol), m);
    }
  table.Write(out);
}

void ConfidenceSection(std::ostream& out, Study& study) {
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
                                       {"AUSE a1", "confidence.a1.ause", 4},
                                       {"D1 AUC", "confidence.d1.auc", 4},
                                       {"optimal D1 AUC", "confidence.d1.optimal_auc", 4}};
  const std::vector<std::pair<std::string, std::string>> kinds = {
      {"conf_net", "(a) ConfidenceNet"}, {"conf_pm", "(b) 1 - L_PM (stereo)"}, {"conf_random", "(c) random"}};
  const std::vector<Measure> measures = {{"", "abs_rel_ause", "AUSE abs_rel", true, 4},
                                         {"", "d1_auc", "D1 AUC", true, 4}};
  for (const Group& g : study.groups()) {
    if (g.loss != kReference || study.Evaluated(g) == 0) continue;
    out << "### `" << g.loss << "`, " << g.world << " world (mean ± s over " << study.Evaluated(g) << " seeds)\n\n";
    std::vector<MarkdownTable::Column> titles = {{"confidence", Align::kLeft}};
    for (const Column& c : columns) titles.push_back({c.title, Align::kRight});
    MarkdownTable table(titles);
    for (const auto& [protocol, label] : kinds) {
      std::vector<std::string> cells = {label};
      for (const Column& c : columns) cells.push_back(study.Cell(g.Names(), protocol, c.key, c.digits));
      table.AddRow(cells);
    }
    table.Write(out);
    out << "Paired per image and seed (A minus B; lower is better for both measures):\n\n";
    MarkdownTable pairs = ComparisonTable();
    for (const auto& [b, b_label] : std::vector<std::pair<std::string, std::string>>{
             {"conf_pm", "1 - L_PM"}, {"conf_random", "random"}}) {
      Contrast c;
      for (const auto& [seed, run] : g.runs) c.push_back({{1.0, run, "conf_net"}, {-1.0, run, b}});
      for (Measure m : measures) {
        m.protocol = "conf_net";
        AddComparison(&pairs, study, "ConfidenceNet - " + b_label, c, m);
      }
    }
    Contrast pm_random;
    for (const auto& [seed, run] : g.runs) pm_random.push_back({{1.0, run, "conf_pm"}, {-1.0, run, "conf_random"}});
    for (const Measure& m : measures) AddComparison(&pairs, study, "1 - L_PM - random", pm_random, m);
    pairs.Write(out);
    const std::string first = g.runs.begin()->second;
    out << "Sparsification plots of " << first << ": [ConfidenceNet](eval/" << first
        << "/conf_net/sparsification.png), [1 - L_PM](eval/" << first << "/conf_pm/sparsification.png), [random](eval/"
        << first << "/conf_random/sparsification.png).\n\n";
  }
}

void StereoSection(std::ostream& out, Study& study) {
  const JsonDocument* opt = study.Metrics("optimizer", "kitti");
  out << "## Stereo reference: the per-image Ceres optimiser of Eq. 2\n\n";
  if (opt == nullptr) {
    out << "No `eval/optimizer/kitti/metrics.json` in this study (not run yet, or not part of it).\n\n";
    return;
  }
  out << "`optimize_disparity` (defaults, image scale 0.5) on " << Fixed(opt->NumberAt("images"), 0)
      << " KITTI 2015 frames of the default world (the `kitti` protocol's frames), beside the networks. It "
         "sees both images at test time, so it is an upper reference, not a competitor.\n\n";
  std::vector<Row> rows = {{"per-image Ceres optimiser (stereo)", {"optimizer"}}};
  for (const Row& r : WorldRows(study, "default", true)) rows.push_back(r);
  MetricsTable(out, study, rows, "kitti",
               {{"D1-all %", "d1_all", 2}, {"abs_rel", "abs_rel", 3}, {"rms", "rms", 3}, {"a1", "a1", 3}});
}

void LandscapeSection(std::ostream& out, const std::string& dir) {
  out << "## Loss landscape on the world's KITTI 2015 pairs (exact GT) beside Aloe\n\n";
  const std::string kitti = dir + "/landscape/stats.json", kitti1 = dir + "/landscape/step_1px/stats.json";
  if (!fs::exists(kitti) || !fs::exists(FLAGS_aloe_stats)) {
    out << "No `landscape/stats.json` in this study (not run yet, or not part of it), or no --aloe_stats file.\n\n";
    return;
  }
  const JsonDocument world = ReadJsonFile(kitti), aloe = ReadJsonFile(FLAGS_aloe_stats);
  const JsonDocument world1 = fs::exists(kitti1) ? ReadJsonFile(kitti1) : JsonDocument();
  const std::string aloe1_path = fs::path(FLAGS_aloe_stats).parent_path().string() + "/step_1px/stats.json";
  const JsonDocument aloe1 = fs::exists(aloe1_path) ? ReadJsonFile(aloe1_path) : JsonDocument();
  out << "`loss_landscape --stats` ([summary](landscape/summary.md)): share of pixels whose global minimum over "
         "the sweep lies within 1 px of the GT (`<=1px`), by texture tertile, and the mean number of local "
         "minima per curve at sweep steps 0.25 and 1 px. Aloe: results/loss_landscape/.\n\n";
  MarkdownTable table({{"loss", Align::kLeft},
                       {"<=1px Aloe", Align::kRight},
                       {"<=1px world", Align::kRight},
                       {"world low / mid / high texture", Align::kRight},
                       {"Aloe low / mid / high", Align::kRight},
                       {"minima 0.25 px Aloe / world", Align::kRight},
                       {"minima 1 px Aloe / world", Align::kRight}});
  for (const std::string loss : {"l1", "zncc5", "zncc7", "zncc9", "zncc11", "zncc_ms"}) {
    const std::string p = "losses." + loss + ".";
    auto tert = [&](const JsonDocument& v) {
      return Fixed(v.NumberAt(p + "by_texture.low.argmin_within_1px"), 3) + " / " +
             Fixed(v.NumberAt(p + "by_texture.mid.argmin_within_1px"), 3) + " / " +
             Fixed(v.NumberAt(p + "by_texture.high.argmin_within_1px"), 3);
    };
    table.AddRow({loss, Fixed(aloe.NumberAt(p + "argmin_within_1px"), 3), Fixed(world.NumberAt(p + "argmin_within_1px"), 3),
                  tert(world), tert(aloe),
                  Fixed(aloe.NumberAt(p + "mean_local_minima"), 1) + " / " + Fixed(world.NumberAt(p + "mean_local_minima"), 1),
                  Fixed(aloe1.NumberAt(p + "mean_local_minima"), 1) + " / " +
                      Fixed(world1.NumberAt(p + "mean_local_minima"), 1)});
  }
  table.Write(out);
}

// The table of uniform_disparity_loss's summary.md, copied as it is.
void StartSection(std::ostream& out, const std::string& dir) {
  out << "## Where training starts: the loss of uniform disparity fields\n\n";
  std::ifstream summary(dir + "/uniform_disparity_loss/summary.md");
  if (!summary) {
    out << "No `uniform_disparity_loss/summary.md` in this study (not run yet, or not part of it).\n\n";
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

// narrow_foreground's summaries (narrow_foreground.sh: the test frames' dense GT, the KITTI
// 2015 frames'; thin_structures.sh: training frames, the one-frame fit), copied as they are.
void NarrowForegroundSection(std::ostream& out, const std::string& dir) {
  out << "## Thin structures: poles, trunks, far cars\n\n";
  bool any = false;
  const std::pair<const char*, const char*> sets[] = {
      {"dense", "the test frames (`narrow_foreground.sh`)"},
      {"kitti", "the KITTI 2015 frames (`narrow_foreground.sh`; `optimizer` is the per-image optimiser of Eq. 2 "
                "at 621 px, `optimizer_<W>px` the same at the nets' input widths, by `thin_structures.sh`)"},
      {"train", "training frames, the nets' own data (`thin_structures.sh`)"},
      {"../overfit_one_frame/narrow_foreground",
       "the one test frame a `zncc` net of the study's size was fitted to alone (`thin_structures.sh`)"},
      {"../local_descent/narrow_foreground/kitti",
       "the KITTI 2015 frames at the nets' input size, after local descent of Eq. 2 (`local_descent`, "
       "`thin_structures.sh` step 4): `<run>_net` is the net's prediction, `_net_descended` the descent from it, "
       "`_pasted` it with the GT on these pixels, `_pasted_descended` the descent from that"},
      {"../local_descent/narrow_foreground/one_frame", "the one-frame fit's frame, the same four states"},
      {"../thin_weight/narrow_foreground",
       "the one-frame fit's frame, fitted again without augmentation: `unweighted`, and `weighted_<K>` with the "
       "frame's narrow-foreground pixels weighted K times in the full-scale left L_PM and L_VR, `gt_target` with an "
       "L1 pull towards the frame's GT beside Eq. 2, `hint_target` towards the per-pixel optimiser's disparity "
       "(`optimizer_hint`) instead (none is the paper's loss; `thin_structures.sh` step 5)"}};
  for (const auto& [set, what] : sets) {
    const std::string file = fs::path("narrow_foreground/" + std::string(set) + "/summary.md").lexically_normal().string();
    std::ifstream summary(dir + "/" + file);
    if (!summary) continue;
    any = true;
    out << "**On " << what << "** ([summary](" << file << ")). " << summary.rdbuf() << "\n";
  }
  if (!any) out << "No `narrow_foreground/*/summary.md` in this study (not run yet, or not part of it).\n\n";
  // local_descent's objectives of the four states, a summary per descended prediction.
  std::vector<std::string> descents;
  if (fs::is_directory(dir + "/local_descent"))
    for (const fs::directory_entry& e : fs::directory_iterator(dir + "/local_descent"))
      if (fs::exists(e.path() / "summary.md")) descents.push_back(e.path().filename().string());
  std::sort(descents.begin(), descents.end());
  for (const std::string& name : descents) {
    const std::string file = "local_descent/" + name + "/summary.md";
    std::ifstream summary(dir + "/" + file);
    out << "**Eq. 2 at the four states from `" << name << "`** ([summary](" << file << ")). " << summary.rdbuf()
        << "\n";
  }
}

void FiguresSection(std::ostream& out, const std::string& dir) {
  out << "## Figures\n\n";
  if (fs::exists(dir + "/confidence_figure.png"))
    out << "Test frames of the default world: input, GT, the `zncc` and `ssim_l1` depths, the ZNCC loss L_PM of "
           "the `zncc` net, its ConfidenceNet output and the overlay (the paper's confidence figure):\n\n"
           "![confidence figure](confidence_figure.png)\n\n";
  out << "Training curves of each run: the links in the set-up table (`runs/<run>/curves.png`).\n\n";
}

int Main() {
  const std::vector<StudyRun> runs = ReadRuns(FLAGS_runs_file);
  if (!fs::is_directory(FLAGS_study_dir)) throw InputError("--study_dir '" + FLAGS_study_dir + "' is not a folder");
  if (FLAGS_batch < 1 || FLAGS_budget_every < 1 || FLAGS_replicates < 100)
    throw InputError("need --batch >= 1, --budget_every >= 1 and --replicates >= 100");
  Study study(FLAGS_study_dir, runs);
  std::ostringstream out;
  out << "# " << FLAGS_title << "\n\n"
      << "Made by `build/experiments/study_report --study_dir " << FLAGS_study_dir << " --runs_file "
      << FLAGS_runs_file << " --aloe_stats " << FLAGS_aloe_stats << (FLAGS_conf.empty() ? "" : " --conf " + FLAGS_conf)
      << " --batch " << FLAGS_batch << " --budget_every " << FLAGS_budget_every
      << (FLAGS_reading.empty() ? "" : " --reading " + FLAGS_reading) << "` from the files of `" << FLAGS_made_by
      << "`. Every depth and "
         "confidence number comes from `eval/<run>/<protocol>/` (metrics.json, per_image.csv); rerun "
         "`evaluate_kitti` with the protocol recorded there to check any cell.\n\n";
  if (!FLAGS_reading.empty()) {
    std::ifstream reading(FLAGS_reading);
    if (!reading) throw InputError("cannot read --reading '" + FLAGS_reading + "'");
    out << reading.rdbuf() << "\n";
  }
  SetupSection(out, runs, FLAGS_study_dir);
  LearningCurvesSection(out, study);
  DepthSection(out, study);
  ComparisonSection(out, study);
  CameraWorldSection(out, study);
  ConfidenceSection(out, study);
  StereoSection(out, study);
  LandscapeSection(out, FLAGS_study_dir);
  StartSection(out, FLAGS_study_dir);
  NarrowForegroundSection(out, FLAGS_study_dir);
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
  gflags::SetUsageMessage("Writes the study's report.md and learning_curves.png from its files.");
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
