// Paired comparison of two trained runs on the same test images, one seed each: issue 25's
// Depth Hints run against the study's run without hints (experiments/study/depth_hints.sh). Per
// protocol and metric: each run's mean, the mean difference A - B with its bootstrap 95 %
// interval over the images (PairedBootstrap with one seed: the interval says nothing about
// seeds), the share of images where A is better, and the verdict the interval supports.
//
//   compare_runs --a results/study_depth_hints:zncc_hints_s1 --b results/study:zncc_s1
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

DEFINE_string(a, "", "Run A as STUDY_DIR:RUN (its evaluations in STUDY_DIR/eval/RUN/).");
DEFINE_string(b, "", "Run B, the same way; the differences are A - B.");
DEFINE_string(metrics, "eigen80:abs_rel,dense:abs_rel,kitti:d1_all,eigen80:a1",
              "protocol:column pairs of per_image.csv; a1..a3 are better higher, every other lower.");
DEFINE_int32(replicates, 10000, "Bootstrap replicates of each comparison.");
DEFINE_string(out, "", "Output folder: summary.md, summary.csv.");

namespace zdepth {
namespace {

struct RunRef {
  std::string dir, run;
  std::string label() const { return run + " (" + dir + ")"; }
};

RunRef ParseRun(const std::string& flag, const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw InputError("--" + flag + " must be STUDY_DIR:RUN, got '" + text + "'");
  return {text.substr(0, colon), text.substr(colon + 1)};
}

struct Row {
  std::string protocol, column;
  bool lower_is_better = true;
  double mean_a = 0.0, mean_b = 0.0;
  PairedComparison c;
};

// The threshold accuracies delta < 1.25^k of evaluate_kitti; every other metric is an error.
bool HigherIsBetter(const std::string& column) { return column == "a1" || column == "a2" || column == "a3"; }

Row Compare(const RunRef& a, const RunRef& b, const std::string& metric) {
  const std::size_t colon = metric.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == metric.size() ||
      metric.find(':', colon + 1) != std::string::npos)
    throw InputError("--metrics: '" + metric + "' is not protocol:column");
  Row row;
  row.protocol = metric.substr(0, colon);
  row.column = metric.substr(colon + 1);
  row.lower_is_better = !HigherIsBetter(row.column);
  const std::map<std::string, double> va = PerImage(a.dir, a.run, row.protocol, row.column);
  const std::map<std::string, double> vb = PerImage(b.dir, b.run, row.protocol, row.column);
  if (va.empty() || vb.empty())
    throw InputError("no " + row.protocol + " evaluation of " + (va.empty() ? a.label() : b.label()));
  if (va.size() != vb.size())
    throw InputError(row.protocol + ": " + a.label() + " has " + std::to_string(va.size()) + " images, " + b.label() +
                     " " + std::to_string(vb.size()));
  std::vector<double> d;
  for (const auto& [name, value] : va) {
    const auto it = vb.find(name);
    if (it == vb.end()) throw InputError(row.protocol + ": image '" + name + "' of " + a.label() + " is not in " + b.label());
    d.push_back(value - it->second);
    row.mean_a += value / static_cast<double>(va.size());
    row.mean_b += it->second / static_cast<double>(va.size());
  }
  row.c = PairedBootstrap({d}, row.lower_is_better, FLAGS_replicates);
  return row;
}

void Write(const RunRef& a, const RunRef& b, const std::vector<Row>& rows) {
  std::filesystem::create_directories(FLAGS_out);
  std::ofstream csv(FLAGS_out + "/summary.csv");
  csv << "protocol,metric,lower_is_better,images,mean_a,mean_b,difference,lo,hi,share_a_better,verdict\n";
  std::ofstream md(FLAGS_out + "/summary.md");
  md << "# " << a.run << " against " << b.run << "\n\n"
     << "A = `" << a.run << "` (" << a.dir << "), B = `" << b.run << "` (" << b.dir << "). Per test image, the "
     << "difference A - B; its mean with the bootstrap 95 % interval over the images (" << FLAGS_replicates
     << " replicates; one seed each, so the interval says nothing about seeds) and the share of the images where A "
     << "is better. Made by `compare_runs --a " << FLAGS_a << " --b " << FLAGS_b << " --metrics " << FLAGS_metrics
     << "`.\n\n| protocol | metric | images | A | B | A - B [95 %] | A better on | verdict for A |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  char line[400];
  for (const Row& r : rows) {
    const std::string verdict = Verdict(r.c, r.lower_is_better);
    std::snprintf(line, sizeof(line), "%s,%s,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.4f,%s\n", r.protocol.c_str(),
                  r.column.c_str(), r.lower_is_better ? 1 : 0, r.c.images, r.mean_a, r.mean_b, r.c.mean, r.c.lo,
                  r.c.hi, r.c.share_a_better, verdict.c_str());
    csv << line;
    std::snprintf(line, sizeof(line), "| %s | %s | %d | %.4f | %.4f | %+.4f [%+.4f, %+.4f] | %.0f %% | %s |\n",
                  r.protocol.c_str(), r.column.c_str(), r.c.images, r.mean_a, r.mean_b, r.c.mean, r.c.lo, r.c.hi,
                  100.0 * r.c.share_a_better, verdict.c_str());
    md << line;
  }
}

int Run() {
  if (FLAGS_a.empty() || FLAGS_b.empty() || FLAGS_out.empty()) throw InputError("need --a, --b and --out");
  if (FLAGS_replicates < 100) throw InputError("--replicates must be >= 100");
  const RunRef a = ParseRun("a", FLAGS_a), b = ParseRun("b", FLAGS_b);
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
