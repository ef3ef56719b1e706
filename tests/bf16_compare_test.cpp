// The bf16 comparison (experiments/bf16/compare_main.cpp) on fixture evaluations written here:
// two fp32 and two bf16 runs on four images, bf16 0.05 worse than fp32 on every image of the
// depth measures and, on KITTI D1-all, better and worse by 1 on alternate images. The report
// must give each run's mean, the cells over the seeds, the paired difference, its interval
// and the reading that follows from them (hand-derived below), and name a missing evaluation.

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

// <dir>/eval/<run>/<protocol>/per_image.csv with column = base + offsets[i] + shift[i].
void WritePerImage(const std::string& dir, const std::string& run, const std::string& protocol, bool d1,
                   double base, const double (&shift)[4]) {
  const std::string folder = dir + "/eval/" + run + "/" + protocol;
  std::filesystem::create_directories(folder);
  const double offsets_abs_rel[] = {0.0, 0.02, -0.01, 0.05}, offsets_d1[] = {0.0, 2.0, -1.0, 5.0};
  std::string csv = "index,name,pixels,abs_rel,sq_rel,rms,log_rms,d1_all,a1,a2,a3\n";
  for (int i = 0; i < 4; ++i) {
    char row[256];
    const double v = base + (d1 ? offsets_d1[i] : offsets_abs_rel[i]) + shift[i];
    if (d1)
      std::snprintf(row, sizeof row, "%d,%s,100,0.1,0,0,0,%.6f,0,0,0\n", i, kImages[i], v);
    else
      std::snprintf(row, sizeof row, "%d,%s,100,%.6f,0,0,0,,0,0,0\n", i, kImages[i], v);
    csv += row;
  }
  FILE* f = std::fopen((folder + "/per_image.csv").c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs(csv.c_str(), f);
  std::fclose(f);
}

class Bf16Compare : public ::testing::Test {
 protected:
  void SetUp() override {
    const double none[4] = {0, 0, 0, 0}, worse[4] = {0.05, 0.05, 0.05, 0.05}, alternate[4] = {1, -1, 1, -1};
    for (int s = 0; s < 2; ++s) {
      const std::string fp32 = "zncc_s" + std::to_string(s + 1), bf16 = "zncc_bf16_s" + std::to_string(s + 1);
      for (const char* protocol : {"eigen80", "dense"}) {
        WritePerImage(dir_.File("fp32"), fp32, protocol, false, 0.20 + 0.02 * s, none);
        WritePerImage(dir_.File("bf16"), bf16, protocol, false, 0.20 + 0.02 * s, worse);
      }
      WritePerImage(dir_.File("fp32"), fp32, "kitti", true, 30.0 + s, none);
      WritePerImage(dir_.File("bf16"), bf16, "kitti", true, 30.0 + s, alternate);
    }
  }
  testing::Outcome Run(const std::string& bf16_runs, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"--fp32_dir", dir_.File("fp32"), "--fp32_runs", "zncc_s1,zncc_s2", "--bf16_dir",
                                     dir_.File("bf16"), "--bf16_runs", bf16_runs, "--out", dir_.File("report.md"),
                                     "--replicates", "500"};
    args.insert(args.end(), extra.begin(), extra.end());
    return testing::RunProgram(std::string(ZDEPTH_BINARY_DIR) + "/experiments/bf16_compare", args,
                               dir_.File("log.txt"), 120);
  }
  KittiTempDir dir_;
};

TEST_F(Bf16Compare, CellsIntervalsAndReadingFollowFromThePerImageValues) {
  const testing::Outcome o = Run("zncc_bf16_s1,zncc_bf16_s2");
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string report = testing::ReadFile(dir_.File("report.md"));
  // fp32 runs: 0.20 and 0.22 plus the offsets' mean 0.015; bf16 0.05 above each. Over the two
  // seeds: mean 0.225, s = 0.02 / sqrt(2) = 0.0141. Every cell differs by 0.05: a degenerate
  // interval, larger than the seed spread 0.02.
  EXPECT_NE(report.find("| eigen80 abs_rel | 0.2150, 0.2350 | 0.2650, 0.2850 | 0.2250 ± 0.0141 | 0.2750 ± 0.0141 | "
                        "0.0500 | [0.0500, 0.0500] | 2 x 4 | worse |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("- **dense abs_rel**: bf16 - fp32 = 0.0500, 95 % interval [0.0500, 0.0500]: bf16 is worse. "
                        "The difference is larger than the seed spread (0.0200"),
            std::string::npos)
      << report;
  // D1: runs 30 + 1.5 and 31 + 1.5, bf16 the same on average; the differences +1, -1, +1, -1
  // average 0, so every interval contains 0.
  EXPECT_NE(report.find("| kitti D1-all % | 31.50, 32.50 | 31.50, 32.50 | 32.00 ± 0.71 | 32.00 ± 0.71 | 0.00 |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("| 2 x 4 | no difference measured |"), std::string::npos) << report;
  EXPECT_NE(report.find("it contains 0, so no difference was measured. The difference is not larger than the seed "
                        "spread (1.00"),
            std::string::npos)
      << report;
}

TEST_F(Bf16Compare, OtherArmsAreNamedByTheirLabels) {
  // experiments/smoothness/run.sh compares two smoothness weights with the same program.
  const testing::Outcome o = Run("zncc_bf16_s1,zncc_bf16_s2", {"--fp32_label", "w_d=0.1", "--bf16_label", "w_d=0.01",
                                                               "--title", "Smoothness", "--about", "Two weights"});
  ASSERT_EQ(o.code, 0) << o.output;
  const std::string report = testing::ReadFile(dir_.File("report.md"));
  EXPECT_EQ(report.rfind("# Smoothness\n", 0), 0u) << report;
  EXPECT_NE(report.find("--fp32_label w_d=0.1 --bf16_label w_d=0.01` (`experiments/bf16/run.sh`). Two weights; seed s"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("| measure | w_d=0.1 runs | w_d=0.01 runs | w_d=0.1 | w_d=0.01 | w_d=0.01 - w_d=0.1 |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("- **dense abs_rel**: w_d=0.01 - w_d=0.1 = 0.0500, 95 % interval [0.0500, 0.0500]: w_d=0.01 "
                        "is worse."),
            std::string::npos)
      << report;
  EXPECT_EQ(report.find("bf16 - fp32"), std::string::npos) << report;
}

TEST_F(Bf16Compare, AMissingEvaluationOrAnUnevenRunListIsAClearError) {
  testing::Outcome o = Run("zncc_bf16_s1,zncc_bf16_s9");
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("no evaluation"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("zncc_bf16_s9"), std::string::npos) << o.output;
  o = Run("zncc_bf16_s1");
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("the same number"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace zdepth
