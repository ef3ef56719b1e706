#ifndef ZDEPTH_EXPERIMENTS_STUDY_PAIRED_BOOTSTRAP_H_
#define ZDEPTH_EXPERIMENTS_STUDY_PAIRED_BOOTSTRAP_H_

// Paired comparison of two configurations A and B of the study (issue 25) on the same test
// images, seed against seed: d[s][i] = metric(A, seed s, image i) - metric(B, seed s, image i).
// The mean difference over every (seed, image) and its bootstrap 95 % interval, resampling
// both sources of variation: each replicate draws S seeds and N images with replacement
// (the same images for every drawn seed, since the seeds were tested on the same images)
// and takes the mean of d over the drawn cells; the interval is the 2.5 and 97.5 %
// percentiles of the replicate means (percentile bootstrap; Efron and Tibshirani, ch. 13).
// With one seed only the images are resampled, and the interval says nothing about seeds.

#include <cstdint>
#include <string>
#include <vector>

namespace zdepth {

struct PairedComparison {
  int seeds = 0, images = 0;
  double mean = 0.0;          // mean of d over every cell
  double lo = 0.0, hi = 0.0;  // the 95 % interval of the mean
  double share_a_better = 0.0;  // of the cells where A is better (ties count one half)
};

// d: S rows of N differences (every row the same N images, in the same order). lower_is_better
// says which sign of d favours A. Deterministic for a given rng_seed. Throws
// std::invalid_argument for no seed, no image, rows of different lengths, a non-finite d or
// replicates < 100.
PairedComparison PairedBootstrap(const std::vector<std::vector<double>>& d, bool lower_is_better,
                                 int replicates = 10000, std::uint64_t rng_seed = 1);

// "better" if the interval lies on A's side of 0, "worse" on the other side, otherwise
// "no difference measured".
std::string Verdict(const PairedComparison& c, bool lower_is_better);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_STUDY_PAIRED_BOOTSTRAP_H_
