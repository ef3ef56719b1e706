// bf16 against fp32 training (issue 28, item 4): the evaluations of runs trained with
// --precision bf16 against the fp32 runs of the same seeds, on the study's test images and
// protocols (experiments/study/evaluate_runs.sh), written as results/bf16/report.md
// (experiments/bf16/run.sh runs it with the defaults below).
//
// Per measure (eigen80 abs_rel, dense abs_rel, KITTI D1-all): each run's mean over the
// images, mean ± s over the seeds per precision, the seed spread (the largest minus the
// smallest run of a precision), and the paired difference bf16 - fp32, seed against seed and
// image against image, with its bootstrap 95 % interval (experiments/study/paired_bootstrap.h).
// The reading follows the numbers: whether the interval contains 0, and whether the mean
// difference is larger than the seed spread of either precision.
//
// flags -> validate -> read -> compare -> report.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/study/markdown_table.h"
#include "experiments/study/paired_bootstrap.h"
#include "experiments/study/seed_statistics.h"
#include "experiments/study/study_files.h"
#include "src/io/stereo_pair.h"

DEFINE_string(fp32_dir, "results/bf16", "The folder of the fp32 runs (its eval/<run>/<protocol>/).");
DEFINE_string(fp32_runs, "zncc_fp32_s1,zncc_fp32_s2", "The fp32 runs, one per seed, comma-separated.");
DEFINE_string(bf16_dir, "results/bf16", "The folder of the bf16 runs (experiments/bf16/run.sh).");
DEFINE_string(bf16_runs, "zncc_bf16_s1,zncc_bf16_s2", "The bf16 runs, in the seed order of --fp32_runs.");
DEFINE_string(out, "results/bf16/report.md", "The Markdown report.");
DEFINE_int32(replicates, 10000, "Bootstrap replicates of each paired comparison.");
// The two arms need not be precisions: experiments/smoothness/run.sh compares two w_d with
// the same program, its own labels and text.
DEFINE_string(fp32_label, "fp32", "Name of the --fp32_runs arm (the baseline) in the report.");
DEFINE_string(bf16_label, "bf16", "Name of the --bf16_runs arm (the one compared) in the report.");
DEFINE_string(title, "bf16 against fp32 training", "The report's heading.");
DEFINE_string(about, "The bf16 runs are the fp32 runs' settings with `--precision bf16` "
                     "(`experiments/bf16/fp32.conf`, `bf16.conf`)",
              "What the arms are: the sentence after the command line.");
DEFINE_string(made_by, "experiments/bf16/run.sh", "The script that runs this, named after the command line.");

namespace zdepth {
namespace {

namespace fs = std::filesystem;

struct Measure {
  std::string protocol, column, label;
  int digits;
};
const std::vector<Measure> kMeasures = {{"eigen80", "abs_rel", "eigen80 abs_rel", 4},
                                        {"dense", "abs_rel", "dense abs_rel", 4},
                                        {"kitti", "d1_all", "kitti D1-all %", 2}};

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

// The runs of one precision, and each run's per-image values of one measure.
struct Arm {
  std::string dir;
  std::vector<std::string> runs;
  std::vector<std::map<std::string, double>> Images(const Measure& m) const {
    std::vector<std::map<std::string, double>> images;
    for (const std::string& run : runs) {
      images.push_back(PerImage(dir, run, m.protocol, m.column));
      if (images.back().empty())
        throw InputError("no evaluation '" + dir + "/eval/" + run + "/" + m.protocol + "/per_image.csv'");
    }
    return images;
  }
};

double MeanOfFinite(const std::map<std::string, double>& images) {
  double sum = 0.0;
  int n = 0;
  for (const auto& [name, v] : images)
    if (std::isfinite(v)) sum += v, ++n;
  return n > 0 ? sum / n : std::nan("");
}

struct MeasureResult {
  std::vector<double> fp32, bf16;  // per run: the mean over its images
  PairedComparison paired;         // bf16 - fp32
};

// d[s][i] = bf16 run s - fp32 run s on image i, over the images both evaluate with a value.
MeasureResult Compare(const Arm& fp32, const Arm& bf16, const Measure& m) {
  const auto a = bf16.Images(m), b = fp32.Images(m);
  MeasureResult r;
  for (const auto& images : b) r.fp32.push_back(MeanOfFinite(images));
  for (const auto& images : a) r.bf16.push_back(MeanOfFinite(images));
  std::vector<std::string> names;
  for (const auto& [name, v] : a[0]) {
    bool everywhere = true;
    for (std::size_t s = 0; s < a.size(); ++s) {
      const auto x = a[s].find(name), y = b[s].find(name);
      everywhere = everywhere && x != a[s].end() && y != b[s].end() && std::isfinite(x->second) &&
                   std::isfinite(y->second);
    }
    if (everywhere) names.push_back(name);
  }
  if (names.empty()) throw InputError("no image of " + m.protocol + " has a value in every run");
  std::vector<std::vector<double>> d(a.size());
  for (std::size_t s = 0; s < a.size(); ++s)
    for (const std::string& name : names) d[s].push_back(a[s].at(name) - b[s].at(name));
  r.paired = PairedBootstrap(d, true, FLAGS_replicates);
  return r;
}

double Spread(const std::vector<double>& v) {
  return v.size() < 2 ? std::nan("") : *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
}

// One sentence per measure, from its numbers alone.
std::string Reading(const Measure& m, const MeasureResult& r) {
  const PairedComparison& c = r.paired;
  const double spread = std::max(Spread(r.fp32), Spread(r.bf16));
  const std::string& a = FLAGS_fp32_label;
  const std::string& b = FLAGS_bf16_label;
  std::ostringstream s;
  s << "- **" << m.label << "**: " << b << " - " << a << " = " << Fixed(c.mean, m.digits) << ", 95 % interval ["
    << Fixed(c.lo, m.digits) << ", " << Fixed(c.hi, m.digits) << "]: ";
  if (c.lo <= 0.0 && c.hi >= 0.0)
    s << "it contains 0, so no difference was measured";
  else
    s << b << " is " << (c.hi < 0.0 ? "better" : "worse");
  s << ". The difference is " << (std::abs(c.mean) > spread ? "larger" : "not larger")
    << " than the seed spread (" << Fixed(spread, m.digits) << ", the larger of the two arms').\n";
  return s.str();
}

void WriteReport(const Arm& fp32, const Arm& bf16, const std::string& path) {
  std::ostringstream out;
  const std::string& a = FLAGS_fp32_label;
  const std::string& b = FLAGS_bf16_label;
  out << "# " << FLAGS_title << "\n\n"
      << "Made by `build/experiments/bf16_compare --fp32_dir " << fp32.dir << " --fp32_runs " << Join(fp32.runs, ",")
      << " --bf16_dir " << bf16.dir << " --bf16_runs " << Join(bf16.runs, ",")
      << (a == "fp32" && b == "bf16" ? "" : " --fp32_label " + a + " --bf16_label " + b) << "` (`" << FLAGS_made_by
      << "`). " << FLAGS_about << "; seed s of one arm is paired with seed s of the other, image with image. Each run's value is the mean over the test images of `eval/<run>/<protocol>/per_image.csv`; "
         "the interval is the paired bootstrap's (images and seeds resampled), the seed spread the largest minus "
         "the smallest run of an arm.\n\n";
  MarkdownTable table({{"measure", MarkdownTable::Align::kLeft},
                       {a + " runs", MarkdownTable::Align::kRight},
                       {b + " runs", MarkdownTable::Align::kRight},
                       {a, MarkdownTable::Align::kRight},
                       {b, MarkdownTable::Align::kRight},
                       {b + " - " + a, MarkdownTable::Align::kRight},
                       {"95 % interval", MarkdownTable::Align::kRight},
                       {"seeds x images", MarkdownTable::Align::kRight},
                       {b + " is", MarkdownTable::Align::kLeft}});
  std::string reading;
  for (const Measure& m : kMeasures) {
    const MeasureResult r = Compare(fp32, bf16, m);
    auto each = [&](const std::vector<double>& v) {
      std::vector<std::string> cells;
      for (double x : v) cells.push_back(Fixed(x, m.digits));
      return Join(cells, ", ");
    };
    const PairedComparison& c = r.paired;
    table.AddRow({m.label, each(r.fp32), each(r.bf16), SeedCell(r.fp32, m.digits), SeedCell(r.bf16, m.digits),
                  Fixed(c.mean, m.digits), "[" + Fixed(c.lo, m.digits) + ", " + Fixed(c.hi, m.digits) + "]",
                  std::to_string(c.seeds) + " x " + std::to_string(c.images), Verdict(c, true)});
    reading += Reading(m, r);
  }
  table.Write(out);
  out << "## Reading\n\n" << reading << "\n";
  std::ofstream file(path);
  if (!file) throw InputError("cannot write '" + path + "'");
  file << out.str();
  std::printf("%s", out.str().c_str());
}

int Main() {
  const Arm fp32{FLAGS_fp32_dir, SplitCommaList(FLAGS_fp32_runs)}, bf16{FLAGS_bf16_dir, SplitCommaList(FLAGS_bf16_runs)};
  if (fp32.runs.empty() || fp32.runs.size() != bf16.runs.size())
    throw InputError("--fp32_runs and --bf16_runs need the same number (>= 1) of runs, one per seed");
  for (const Arm* arm : {&fp32, &bf16})
    if (!fs::is_directory(arm->dir)) throw InputError("'" + arm->dir + "' is not a folder");
  if (FLAGS_replicates < 100) throw InputError("--replicates must be >= 100");
  if (fs::path(FLAGS_out).has_parent_path()) fs::create_directories(fs::path(FLAGS_out).parent_path());
  WriteReport(fp32, bf16, FLAGS_out);
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (argc > 1) throw zdepth::InputError(std::string("unexpected argument '") + argv[1] + "'");
    return zdepth::Main();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bf16_compare: error: %s\n", e.what());
    return 1;
  }
}
