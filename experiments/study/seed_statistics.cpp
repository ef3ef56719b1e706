#include "experiments/study/seed_statistics.h"

#include <cmath>
#include <cstdio>

namespace zdepth {

SeedSummary SummarizeSeeds(const std::vector<double>& values) {
  SeedSummary s;
  double sum = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v;
    ++s.n;
  }
  if (s.n == 0) return {0, std::nan(""), std::nan("")};
  s.mean = sum / s.n;
  if (s.n < 2) {
    s.sd = std::nan("");
    return s;
  }
  double squares = 0.0;
  for (double v : values)
    if (std::isfinite(v)) squares += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(squares / (s.n - 1));
  return s;
}

std::string Fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

std::string SeedCell(const std::vector<double>& values, int digits) {
  const SeedSummary s = SummarizeSeeds(values);
  if (s.n == 0) return "-";
  if (s.n == 1) return Fixed(s.mean, digits);
  return Fixed(s.mean, digits) + " ± " + Fixed(s.sd, digits);
}

}  // namespace zdepth
