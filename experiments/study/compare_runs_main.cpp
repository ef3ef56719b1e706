// Paired comparison of two configurations' runs on the same test images, seed k of A against
// seed k of B: issue 25's Depth Hints runs against the study's runs without hints
// (experiments/study/depth_hints.sh). Per protocol and metric: each side's mean, the mean
// difference A - B with its bootstrap 95 % interval resampling the images and the seeds
// (PairedBootstrap; with one seed the interval says nothing about seeds), the share of the
// (seed, image) cells where A is better, and the verdict the interval supports.
//
//   compare_runs --a results/study_depth_hints:zncc_hints_s1,zncc_hints_s2 --b results/study:zncc_s1,zncc_s2
//       --out results/study_depth_hints/comparison
//
// flags -> validate -> read each metric's per-image values of both runs (evaluate_runs.sh's
// eval/<run>/<protocol>/per_image.csv) -> compare -> write summary.md and summary.csv.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "experiments/study/paired_bootstrap.h"
#include "experiments/study/study_files.h"
#include "src/io/stereo_pair.h"

DEFINE_string(a, "", "Side A as STUDY_DIR:RUN[,RUN...], one run per seed (evaluations in STUDY_DIR/eval/RUN/).");
DEFINE_string(b, "", "Side B, the same way and as many runs, paired in order; the differences are A - B.");
DEFINE_string(metrics, "eigen80:abs_rel,dense:abs_rel,kitti:d1_all,eigen80:a1",
              "protocol:column pairs of per_image.csv; a1..a3 are better higher, every other lower.");
DEFINE_int32(replicates, 10000, "Bootstrap replicates of each comparison.");
DEFINE_string(out, "", "Output folder: summary.md, summary.csv.");

namespace zdepth {
namespace {

struct Side {
  std::string dir;
  std::vector<std::string> runs;  // one per seed
  std::string names() const {
    std::string text;
    for (const std::string& r : runs) text += (text.empty() ? "`" : ", `") + r + "`";
    return text;
  }
};

Side ParseSide(const std::string& flag, const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw InputError("--" + flag + " must be STUDY_DIR:RUN[,RUN...], got '" + text + "'");
  Side side{text.substr(0, colon), SplitCommaList(text.substr(colon + 1))};
  if (side.runs.empty()) throw InputError("--" + flag + " names no run");
  return side;
}

struct Row {
  std::string protocol, column;
  bool lower_is_better = true;
  double mean_a = 0.0, mean_b = 0.0;
  PairedComparison c;
};

// The threshold accuracies delta < 1.25^k of evaluate_kitti; every other metric is an error.
bool HigherIsBetter(const std::string& column) { return column == "a1" || column == "a2" || column == "a3"; }

Row Compare(const Side& a, const Side& b, const std::string& metric) {
  const std::size_t colon = metric.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == metric.size() ||
      metric.find(':', colon + 1) != std::string::npos)
    throw InputError("--metrics: '" + metric + "' is not protocol:column");
  Row row;
  row.protocol = metric.substr(0, colon);
  row.column = metric.substr(colon + 1);
  row.lower_is_better = !HigherIsBetter(row.column);
  std::vector<std::vector<double>> d;
  std::size_t cells = 0;
  for (std::size_t k = 0; k < a.runs.size(); ++k) {
    const std::map<std::string, double> va = PerImage(a.dir, a.runs[k], row.protocol, row.column);
    const std::map<std::string, double> vb = PerImage(b.dir, b.runs[k], row.protocol, row.column);
    if (va.empty() || vb.empty())
      throw InputError("no " + row.protocol + " evaluation of " + (va.empty() ? a.dir + "/eval/" + a.runs[k]
                                                                               : b.dir + "/eval/" + b.runs[k]));
    if (va.size() != vb.size())
      throw InputError(row.protocol + ": " + a.runs[k] + " has " + std::to_string(va.size()) + " images, " +
                       b.runs[k] + " " + std::to_string(vb.size()));
    d.emplace_back();
    for (const auto& [name, value] : va) {
      const auto it = vb.find(name);
      if (it == vb.end()) throw InputError(row.protocol + ": image '" + name + "' of " + a.runs[k] + " is not in " + b.runs[k]);
      d.back().push_back(value - it->second);
      row.mean_a += value;
      row.mean_b += it->second;
      ++cells;
    }
  }
  row.mean_a /= static_cast<double>(cells);
  row.mean_b /= static_cast<double>(cells);
  row.c = PairedBootstrap(d, row.lower_is_better, FLAGS_replicates);
  return row;
}

void Write(const Side& a, const Side& b, const std::vector<Row>& rows) {
  std::filesystem::create_directories(FLAGS_out);
  std::ofstream csv(FLAGS_out + "/summary.csv");
  csv << "protocol,metric,lower_is_better,seeds,images,mean_a,mean_b,difference,lo,hi,share_a_better,verdict\n";
  std::ofstream md(FLAGS_out + "/summary.md");
  md << "# " << a.names() << " against " << b.names() << "\n\n"
     << "A = " << a.names() << " (" << a.dir << "), B = " << b.names() << " (" << b.dir << "), seed k of A paired "
     << "with seed k of B. Per test image, the difference A - B; its mean with the bootstrap 95 % interval "
     << "resampling the images and the seeds (" << FLAGS_replicates << " replicates"
     << (a.runs.size() == 1 ? "; one seed, so the interval says nothing about seeds" : "")
     << ") and the share of the (seed, image) cells where A is better. Made by `compare_runs --a " << FLAGS_a
     << " --b " << FLAGS_b << " --metrics " << FLAGS_metrics << "`.\n\n"
     << "| protocol | metric | seeds x images | A | B | A - B [95 %] | A better on | verdict for A |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  char line[400];
  for (const Row& r : rows) {
    const std::string verdict = Verdict(r.c, r.lower_is_better);
    std::snprintf(line, sizeof(line), "%s,%s,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.4f,%s\n", r.protocol.c_str(),
                  r.column.c_str(), r.lower_is_better ? 1 : 0, r.c.seeds, r.c.images, r.mean_a, r.mean_b, r.c.mean,
                  r.c.lo, r.c.hi, r.c.share_a_better, verdict.c_str());
    csv << line;
    std::snprintf(line, sizeof(line), "| %s | %s | %d x %d | %.4f | %.4f | %+.4f [%+.4f, %+.4f] | %.0f %% | %s |\n",
                  r.protocol.c_str(), r.column.c_str(), r.c.seeds, r.c.images, r.mean_a, r.mean_b, r.c.mean, r.c.lo, r.c.hi,
                  100.0 * r.c.share_a_better, verdict.c_str());
    md << line;
  }
}

int Run() {
  if (FLAGS_a.empty() || FLAGS_b.empty() || FLAGS_out.empty()) throw InputError("need --a, --b and --out");
  if (FLAGS_replicates < 100) throw InputError("--replicates must be >= 100");
  const Side a = ParseSide("a", FLAGS_a), b = ParseSide("b", FLAGS_b);
  if (a.runs.size() != b.runs.size())
    throw InputError("--a has " + std::to_string(a.runs.size()) + " runs, --b " + std::to_string(b.runs.size()) +
                     "; seed k of one is paired with seed k of the other");
  const std::vector<std::string> metrics = SplitCommaList(FLAGS_metrics);
  if (metrics.empty()) throw InputError("--metrics names no metric");
  std::vector<Row> rows;
  for (const std::string& m : metrics) rows.push_back(Compare(a, b, m));
  Write(a, b, rows);
  std::printf("compare_runs: wrote %s/summary.md and summary.csv (%zu metrics)\n", FLAGS_out.c_str(), rows.size());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("compare_runs --a STUDY_DIR:RUN --b STUDY_DIR:RUN --out DIR");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (argc > 1) throw zdepth::InputError(std::string("unexpected argument '") + argv[1] + "'");
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_runs: error: %s\n", e.what());
    return 1;
  }
}
