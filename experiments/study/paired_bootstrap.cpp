#include "experiments/study/paired_bootstrap.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace zdepth {

PairedComparison PairedBootstrap(const std::vector<std::vector<double>>& d, bool lower_is_better, int replicates,
                                 std::uint64_t rng_seed) {
  if (d.empty()) throw std::invalid_argument("paired bootstrap: no seed");
  const std::size_t n = d[0].size();
  if (n == 0) throw std::invalid_argument("paired bootstrap: no image");
  if (replicates < 100) throw std::invalid_argument("paired bootstrap: need >= 100 replicates");
  PairedComparison c;
  c.seeds = static_cast<int>(d.size());
  c.images = static_cast<int>(n);
  double sum = 0.0, better = 0.0;
  for (const std::vector<double>& row : d) {
    if (row.size() != n) throw std::invalid_argument("paired bootstrap: seeds with different image counts");
    for (double v : row) {
      if (!std::isfinite(v)) throw std::invalid_argument("paired bootstrap: a difference is not finite");
      sum += v;
      better += v == 0.0 ? 0.5 : (lower_is_better ? v < 0.0 : v > 0.0);
    }
  }
  const double cells = static_cast<double>(d.size() * n);
  c.mean = sum / cells;
  c.share_a_better = better / cells;

  std::mt19937_64 rng(rng_seed);
  std::uniform_int_distribution<std::size_t> pick_seed(0, d.size() - 1), pick_image(0, n - 1);
  std::vector<std::size_t> seeds(d.size()), images(n);
  std::vector<double> means(replicates);
  for (int r = 0; r < replicates; ++r) {
    for (std::size_t& s : seeds) s = pick_seed(rng);
    for (std::size_t& i : images) i = pick_image(rng);
    double total = 0.0;
    for (std::size_t s : seeds)
      for (std::size_t i : images) total += d[s][i];
    means[r] = total / cells;
  }
  std::sort(means.begin(), means.end());
  auto percentile = [&](double p) {
    const double pos = p * (replicates - 1);
    const std::size_t k = static_cast<std::size_t>(std::floor(pos));
    const double f = pos - k;
    return k + 1 < means.size() ? means[k] + f * (means[k + 1] - means[k]) : means[k];
  };
  c.lo = percentile(0.025);
  c.hi = percentile(0.975);
  return c;
}

std::string Verdict(const PairedComparison& c, bool lower_is_better) {
  if (c.hi < 0.0) return lower_is_better ? "better" : "worse";
  if (c.lo > 0.0) return lower_is_better ? "worse" : "better";
  return "no difference measured";
}

}  // namespace zdepth
