// The study report's building blocks (experiments/study/, issue 25): the cell over seeds
// (mean ± sample standard deviation, for any number of seeds), the Markdown table writer and
// the paired bootstrap. Expected values are derived here by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/study/markdown_table.h"
#include "experiments/study/paired_bootstrap.h"
#include "experiments/study/seed_statistics.h"
#include "experiments/study/study_files.h"

namespace zdepth {
namespace {

TEST(SplitCommaList, KeepsEveryItemInOrderAndDropsEmptyOnes) {
  EXPECT_EQ(SplitCommaList("a,b c,,d,"), (std::vector<std::string>{"a", "b c", "d"}));
  EXPECT_EQ(SplitCommaList("w_d 0.1 s1=results/x,y"), (std::vector<std::string>{"w_d 0.1 s1=results/x", "y"}));
  EXPECT_TRUE(SplitCommaList(",").empty());
  EXPECT_TRUE(SplitCommaList("").empty());
}

TEST(SeedCell, IsTheMeanAndTheSampleStandardDeviationOfEverySeed) {
  // Three seeds, the middle one far from the others: mean 0.24; deviations 0.06, -0.14,
  // 0.08, sum of squares 0.0296, s = sqrt(0.0296 / 2) = 0.12166. A cell of the first and
  // last seed alone would read 0.310 ± 0.010.
  EXPECT_EQ(SeedCell({0.30, 0.10, 0.32}, 3), "0.240 ± 0.122");
  // Four seeds 1..4: s = sqrt(5 / 3) = 1.29099.
  EXPECT_EQ(SeedCell({1.0, 2.0, 3.0, 4.0}, 3), "2.500 ± 1.291");
  EXPECT_EQ(SeedCell({0.2, 0.4}, 2), "0.30 ± 0.14");  // s = 0.1 sqrt(2)
  EXPECT_EQ(SeedCell({0.3}, 3), "0.300");
  EXPECT_EQ(SeedCell({}, 3), "-");
  // A missing evaluation (NaN) is left out, not averaged in.
  EXPECT_EQ(SeedCell({0.30, NAN, 0.10, 0.32}, 3), "0.240 ± 0.122");
  EXPECT_EQ(SeedCell({NAN}, 3), "-");
}

TEST(SeedCell, SummaryCountsTheFiniteSeeds) {
  const SeedSummary s = SummarizeSeeds({2.0, INFINITY, 4.0});
  EXPECT_EQ(s.n, 2);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(2.0));
  EXPECT_TRUE(std::isnan(SummarizeSeeds({5.0}).sd));
}

TEST(MarkdownTable, WritesHeaderAlignmentAndEscapedRows) {
  MarkdownTable t({{"run", MarkdownTable::Align::kLeft}, {"abs_rel", MarkdownTable::Align::kRight}});
  t.AddRow({"a|b", "0.1"});
  t.AddRow({"two\nlines", "-"});
  std::ostringstream out;
  t.Write(out);
  EXPECT_EQ(out.str(), "| run | abs_rel |\n|---|---:|\n| a\\|b | 0.1 |\n| two lines | - |\n\n");
  EXPECT_EQ(t.rows(), 2);
  EXPECT_THROW(t.AddRow({"only one"}), std::invalid_argument);
  EXPECT_THROW(MarkdownTable({}), std::invalid_argument);
}

TEST(PairedBootstrap, AConstantDifferenceHasADegenerateInterval) {
  const PairedComparison c = PairedBootstrap({{0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}}, true, 500);
  EXPECT_EQ(c.seeds, 2);
  EXPECT_EQ(c.images, 3);
  EXPECT_NEAR(c.mean, 0.5, 1e-12);
  EXPECT_NEAR(c.lo, 0.5, 1e-12);
  EXPECT_NEAR(c.hi, 0.5, 1e-12);
  EXPECT_EQ(c.share_a_better, 0.0);  // A higher on a lower-is-better measure
  EXPECT_EQ(PairedBootstrap({{0.5, -0.5, 0.0}}, false, 500).share_a_better, 0.5);  // a tie counts one half
  EXPECT_EQ(Verdict(c, true), "worse");
}

TEST(PairedBootstrap, OneSeedsIntervalIsTheStandardErrorsOfTheImages) {
  // N = 400 differences ~ N(-0.1, 1): the mean's standard error is s / sqrt(N) ~ 0.05, so
  // the percentile interval is mean -/+ 1.96 s / sqrt(N) up to the bootstrap's noise.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(-0.1, 1.0);
  std::vector<double> d(400);
  for (double& v : d) v = noise(rng);
  double mean = 0.0, var = 0.0;
  for (double v : d) mean += v / d.size();
  for (double v : d) var += (v - mean) * (v - mean) / (d.size() - 1);
  const double half = 1.96 * std::sqrt(var / d.size());
  const PairedComparison c = PairedBootstrap({d}, true, 20000, 3);
  EXPECT_NEAR(c.mean, mean, 1e-12);
  EXPECT_NEAR(c.lo, mean - half, 0.1 * half);
  EXPECT_NEAR(c.hi, mean + half, 0.1 * half);
}

TEST(PairedBootstrap, SeedToSeedVariationWidensTheInterval) {
  // 3 seeds whose means differ by -1, 0, +1 over 50 nearly equal images: resampling the
  // seeds, the replicate mean is the mean of 3 draws from {-1, 0, 1}, standard deviation
  // sqrt(2/3) / sqrt(3) = 0.47, so the interval spans about -0.9 .. 0.9. Resampling only the
  // images would have given a width of ~0.01.
  std::vector<std::vector<double>> d(3, std::vector<double>(50));
  for (int s = 0; s < 3; ++s)
    for (int i = 0; i < 50; ++i) d[s][i] = (s - 1) + 0.01 * ((i % 5) - 2);
  const PairedComparison c = PairedBootstrap(d, true, 5000);
  EXPECT_NEAR(c.mean, 0.0, 1e-12);
  EXPECT_LT(c.lo, -0.5);
  EXPECT_GT(c.hi, 0.5);
  EXPECT_EQ(Verdict(c, true), "no difference measured");
}

TEST(PairedBootstrap, VerdictFollowsTheIntervalAndTheMeasuresDirection) {
  PairedComparison c;
  c.lo = -0.3;
  c.hi = -0.1;
  EXPECT_EQ(Verdict(c, true), "better");
  EXPECT_EQ(Verdict(c, false), "worse");
  c.hi = 0.2;
  EXPECT_EQ(Verdict(c, true), "no difference measured");
  c.lo = 0.1;
  EXPECT_EQ(Verdict(c, true), "worse");
  EXPECT_EQ(Verdict(c, false), "better");
}

TEST(PairedBootstrap, RefusesWhatItCannotCompare) {
  EXPECT_THROW(PairedBootstrap({}, true), std::invalid_argument);
  EXPECT_THROW(PairedBootstrap({{}}, true), std::invalid_argument);
  EXPECT_THROW(PairedBootstrap({{1.0, 2.0}, {1.0}}, true), std::invalid_argument);
  EXPECT_THROW(PairedBootstrap({{1.0, NAN}}, true), std::invalid_argument);
  EXPECT_THROW(PairedBootstrap({{1.0}}, true, 10), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
