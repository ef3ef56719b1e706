#ifndef ZDEPTH_EXPERIMENTS_STUDY_SEED_STATISTICS_H_
#define ZDEPTH_EXPERIMENTS_STUDY_SEED_STATISTICS_H_

// A study's cell over the seeds of one configuration: the mean and the sample standard
// deviation s = sqrt(sum (x_k - mean)^2 / (n - 1)), for any number n of seeds.

#include <string>
#include <vector>

namespace zdepth {

struct SeedSummary {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;  // NaN for n < 2
};

// Over the finite values; n = 0 (mean NaN) if there are none.
SeedSummary SummarizeSeeds(const std::vector<double>& values);

// "-" for no value, the value for one, "mean ± s" for several, each with `digits` decimals.
std::string SeedCell(const std::vector<double>& values, int digits);

// printf("%.*f"), or "-" for a value that is not finite.
std::string Fixed(double value, int digits);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_STUDY_SEED_STATISTICS_H_
