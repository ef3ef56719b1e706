// compare_runs (experiments/study/compare_runs_main.cpp) on evaluations written here, whose
// per-image differences are known: A's abs_rel is B's + 0.01 on every image and its a1 B's +
// 0.02, for two seeds, so every resampled mean of A - B is exactly that, the interval is a
// point, and the verdict follows from the metric's direction (abs_rel lower is better, a1
// higher). Images are paired by name, whatever their order in the files.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/study/study_files.h"
#include "tests/child_process.h"
#include "tests/kitti_test_files.h"

namespace zdepth {
namespace {

using testing::KittiTempDir;

// <dir>/eval/<run>/eigen80/per_image.csv: image k (written in the given order) has abs_rel
// 0.1 + 0.01 k + abs_offset and a1 0.7 + 0.01 k + a1_offset.
void WriteRun(const KittiTempDir& dir, const std::string& run, double abs_offset, double a1_offset,
              const std::vector<int>& order) {
  std::filesystem::create_directories(dir.File("eval/" + run + "/eigen80"));
  std::string csv = "index,name,pixels,abs_rel,sq_rel,rms,log_rms,d1_all,a1,a2,a3\n";
  for (int k : order) {
    char row[200];
    std::snprintf(row, sizeof row, "%d,img%d.jpg,100,%.6f,0,0,0,,%.6f,0,0\n", k, k, 0.1 + 0.01 * k + abs_offset,
                  0.7 + 0.01 * k + a1_offset);
    csv += row;
  }
  dir.Write("eval/" + run + "/eigen80/per_image.csv", csv);
}

testing::Outcome Compare(const KittiTempDir& dir, const std::string& a, const std::string& b) {
  return testing::RunProgram(std::string(ZDEPTH_BINARY_DIR) + "/experiments/compare_runs",
                             {"--a", dir.path() + ":" + a, "--b", dir.path() + ":" + b, "--metrics",
                              "eigen80:abs_rel,eigen80:a1", "--replicates", "500", "--out", dir.File("out")},
                             dir.File("log.txt"), 60);
}

TEST(CompareRuns, KnownDifferencesGiveTheirIntervalAndVerdict) {
  KittiTempDir dir;
  WriteRun(dir, "a1", 0.01, 0.02, {0, 1, 2, 3, 4});
  WriteRun(dir, "a2", 0.01, 0.02, {4, 3, 2, 1, 0});
  WriteRun(dir, "b1", 0.0, 0.0, {2, 0, 4, 1, 3});
  WriteRun(dir, "b2", 0.0, 0.0, {0, 1, 2, 3, 4});
  const testing::Outcome o = Compare(dir, "a1,a2", "b1,b2");
  ASSERT_EQ(o.code, 0) << o.output;
  const CsvTable t = ReadCsv(dir.File("out/summary.csv"));
  ASSERT_EQ(t.rows.size(), 2u);
  const int seeds = t.Column("seeds"), images = t.Column("images"), diff = t.Column("difference"),
            lo = t.Column("lo"), hi = t.Column("hi"), share = t.Column("share_a_better"), verdict = t.Column("verdict");
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(t.Number(r, seeds), 2);
    EXPECT_EQ(t.Number(r, images), 5);
    const double expected = r == 0 ? 0.01 : 0.02;
    EXPECT_NEAR(t.Number(r, diff), expected, 1e-6);
    EXPECT_NEAR(t.Number(r, lo), expected, 1e-6);
    EXPECT_NEAR(t.Number(r, hi), expected, 1e-6);
  }
  // abs_rel: A higher on every image, so worse everywhere; a1: A higher, better everywhere.
  EXPECT_EQ(t.Number(0, share), 0.0);
  EXPECT_EQ(t.rows[0][verdict], "worse");
  EXPECT_EQ(t.Number(1, share), 1.0);
  EXPECT_EQ(t.rows[1][verdict], "better");
}

TEST(CompareRuns, UnpairedSeedsOrImagesAreErrors) {
  KittiTempDir dir;
  WriteRun(dir, "a", 0.01, 0.0, {0, 1, 2});
  WriteRun(dir, "b", 0.0, 0.0, {0, 1, 2});
  WriteRun(dir, "c", 0.0, 0.0, {0, 1, 3});
  testing::Outcome o = Compare(dir, "a,a", "b");
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.output.find("--a has 2 runs, --b 1"), std::string::npos) << o.output;
  o = Compare(dir, "a", "c");
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.output.find("image 'img2.jpg' of a is not in c"), std::string::npos) << o.output;
  o = Compare(dir, "a", "nosuchrun");
  EXPECT_NE(o.code, 0);
  EXPECT_NE(o.output.find("no eigen80 evaluation"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace zdepth
