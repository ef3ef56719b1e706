// The study's report (experiments/study/report_main.cpp) on a fixture study written here:
// three seeds of two losses with known metrics and per-image values. The report must give
// the cells as mean ± sample standard deviation over all three seeds, a paired comparison
// whose interval and verdict follow from the per-image differences, the ranking by budget
// and the learning-curve figure.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/child_process.h"
#include "tests/kitti_test_files.h"

namespace zdepth {
namespace {

using testing::KittiTempDir;

const char* const kImages[] = {"a.jpg", "b.jpg", "c.jpg", "d.jpg"};

// eval/<run>/<protocol>/{metrics.json, per_image.csv} with abs_rel = base + offset[i] per image.
void WriteEvaluation(const KittiTempDir& dir, const std::string& run, const std::string& protocol, double mean,
                     double base) {
  const std::string folder = "eval/" + run + "/" + protocol;
  std::filesystem::create_directories(dir.File(folder));
  char json[256];
  std::snprintf(json, sizeof json, "{\"split\": \"eigen\", \"images\": 4, \"abs_rel\": %.6f, \"d1_all\": null}\n", mean);
  dir.Write(folder + "/metrics.json", json);
  std::string csv = "index,name,pixels,abs_rel,sq_rel,rms,log_rms,d1_all,a1,a2,a3\n";
  const double offsets[] = {0.0, 0.02, -0.01, 0.05};
  for (int i = 0; i < 4; ++i) {
    char row[256];
    std::snprintf(row, sizeof row, "%d,%s,100,%.6f,0,0,0,,0,0,0\n", i, kImages[i], base + offsets[i]);
    csv += row;
  }
  dir.Write(folder + "/per_image.csv", csv);
}

void WriteValidation(const KittiTempDir& dir, const std::string& run, double at_1000, double at_2000) {
  std::filesystem::create_directories(dir.File("runs/" + run));
  char csv[256];
  std::snprintf(csv, sizeof csv, "step,total,abs_rel,d1_all\n1000,0.1,%.4f,40\n2000,0.1,%.4f,30\n", at_1000, at_2000);
  dir.Write("runs/" + run + "/val.csv", csv);
  dir.Write("runs/" + run + "/provenance.tsv",
            "commit\tchanged_source_files\ttrain_sha256\tcpu\tthreads\tstarted\n"
            "abc123\t0\t0123456789abcdef\tTest CPU\t1\t2026-01-01T00:00:00Z\n"
            "def456\t0\t0123456789abcdef\tTest CPU\t1\t2026-01-02T00:00:00Z\n");
}

// study_report on the fixture study in dir (runs.txt there, no Aloe statistics).
testing::Outcome RunReport(const KittiTempDir& dir) {
  return testing::RunProgram(std::string(ZDEPTH_BINARY_DIR) + "/experiments/study_report",
                             {"--study_dir", dir.path(), "--runs_file", dir.File("runs.txt"), "--aloe_stats",
                              dir.File("none.json"), "--replicates", "500"},
                             dir.File("log.txt"), 120);
}

TEST(StudyReport, CellsOverThreeSeedsComparisonsAndCurvesFollowFromTheFiles) {
  KittiTempDir dir;
  dir.Write("runs.txt",
            "zncc_s1 zncc default 1\nzncc_s2 zncc default 2\nzncc_s3 zncc default 3\n"
            "l1_s1 l1 default 1\nl1_s2 l1 default 2\nl1_s3 l1 default 3\n");
  const double zncc[] = {0.30, 0.10, 0.32};
  for (int s = 0; s < 3; ++s) {
    const std::string z = "zncc_s" + std::to_string(s + 1), l = "l1_s" + std::to_string(s + 1);
    for (const char* protocol : {"eigen80", "dense"}) {
      // l1 is 0.1 worse on every image of every seed: the difference is exactly -0.1.
      WriteEvaluation(dir, z, protocol, zncc[s], 0.2 + 0.01 * s);
      WriteEvaluation(dir, l, protocol, zncc[s] + 0.1, 0.3 + 0.01 * s);
    }
    WriteValidation(dir, z, 0.30, 0.20);
    WriteValidation(dir, l, 0.25 + 0.01 * s, 0.22);
  }
  const testing::Outcome o = RunReport(dir);
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string report = testing::ReadFile(dir.File("report.md"));
  // The eigen80 cell of zncc: mean 0.24, s 0.12166 (not the two-seed 0.310 ± 0.010).
  EXPECT_NE(report.find("| `zncc` (3 seeds) | 0.240 ± 0.122 |"), std::string::npos) << report;
  EXPECT_NE(report.find("| `l1` (3 seeds) | 0.340 ± 0.122 |"), std::string::npos) << report;
  // 3 seeds x 4 images, every difference -0.1: a degenerate interval, zncc better everywhere.
  EXPECT_NE(report.find("| `zncc` - `l1` | eigen80 abs_rel | 3 x 4 | -0.1000 | [-0.1000, -0.1000] | 100 % | better |"),
            std::string::npos)
      << report;
  // The ranking by budget: at step 1000 l1 (mean 0.26) is ahead, at 2000 zncc (0.20 < 0.22).
  EXPECT_NE(report.find("| 1000 | 0.300 ± 0.000 (3) | 0.260 ± 0.010 (3) | l1 < zncc |"), std::string::npos) << report;
  EXPECT_NE(report.find("| 2000 | 0.200 ± 0.000 (3) | 0.220 ± 0.000 (3) | zncc < l1 |"), std::string::npos) << report;
  EXPECT_NE(report.find("abc123, def456"), std::string::npos);
  // Two pieces at two commits with one program: its hash once.
  EXPECT_NE(report.find("| `0123456789abcdef` |"), std::string::npos);
  EXPECT_NE(report.find("Test CPU"), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(dir.File("learning_curves.png")), 1000u);
}

// The set-up table's timing: the median step is batch / images_per_s over the log rows after
// step 1 (4 / {8, 4, 5} = {0.5, 1.0, 0.8} s: median 0.8); the wall time is the sum of the
// timed pieces, and a run with a piece that has no time (two pieces, one line) is a lower bound.
TEST(StudyReport, TheSetUpTableTimesEveryPieceAndMarksARunWithAnUntimedOne) {
  KittiTempDir dir;
  dir.Write("runs.txt", "zncc_s1 zncc default 1\nl1_s1 l1 default 1\n");
  const std::string provenance =
      "commit\tchanged_source_files\ttrain_sha256\tcpu\tthreads\tstarted\n"
      "abc123\t0\t0123456789abcdef\tTest CPU\t1\t2026-01-01T00:00:00Z\n"
      "abc123\t0\t0123456789abcdef\tTest CPU\t1\t2026-01-02T00:00:00Z\n";
  for (const char* run : {"zncc_s1", "l1_s1"}) {
    std::filesystem::create_directories(dir.File(std::string("runs/") + run));
    dir.Write(std::string("runs/") + run + "/log.csv",
              "step,total,images_per_s\n1,0.3,2\n50,0.2,8\n100,0.2,4\n150,0.1,5\n");
    dir.Write(std::string("runs/") + run + "/provenance.tsv", provenance);
    dir.Write(std::string("runs/") + run + "/done", "150\n");
  }
  // Both pieces timed (a killed one timed on resume carries its start): 600 + 1200 s.
  dir.Write("runs/zncc_s1/wall_seconds", "600 2026-01-01T00:00:00Z\n1200 2026-01-02T00:00:00Z\n");
  // The first piece was killed before pieces were timed on resume: only the second's 600 s.
  dir.Write("runs/l1_s1/wall_seconds", "600\n");
  const testing::Outcome o = RunReport(dir);
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string report = testing::ReadFile(dir.File("report.md"));
  EXPECT_NE(report.find("| zncc_s1 | zncc | default | 1 | 150 | 600 | 0.800 | 30.0 | abc123 |"), std::string::npos)
      << report;
  EXPECT_NE(report.find("| l1_s1 | l1 | default | 1 | 150 | 600 | 0.800 | >= 10.0 | abc123 |"), std::string::npos)
      << report;
}

TEST(StudyReport, AMissingRunsFileIsAClearErrorAndANonZeroExit) {
  KittiTempDir dir;
  const testing::Outcome o =
      testing::RunProgram(std::string(ZDEPTH_BINARY_DIR) + "/experiments/study_report",
                          {"--study_dir", dir.path(), "--runs_file", dir.File("nothing.txt")}, dir.File("log.txt"), 60);
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.output.find("cannot read"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace zdepth
