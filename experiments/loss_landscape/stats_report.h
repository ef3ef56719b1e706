#ifndef ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_STATS_REPORT_H_
#define ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_STATS_REPORT_H_

// The statistics run's files: stats.json (the exact shape), pixels.csv (one row
// per drawn pixel, so any other split can be recomputed) and summary.md (the tables and
// one verdict per claim of the paper, each computed from the numbers).

#include <cstdint>
#include <string>
#include <vector>

#include "experiments/loss_landscape/representative.h"
#include "src/landscape/landscape_statistics.h"

namespace zdepth {

struct StatsRun {
  std::string image;       // pair name
  double scale = 0.5;
  int pixels = 0;
  uint32_t seed = 1;
  DisparitySweep sweep;
  int border = 0;
  NeighbourhoodOptions neighbourhood;
  double edge_range = 0.0;
  std::string command;     // how the run was started, for summary.md
  double seconds = 0.0;    // wall time of the curve evaluation
  int threads = 1;
};

void WriteStatsJson(const std::string& path, const StatsRun& run, const std::vector<PixelRecord>& records);

void WritePixelsCsv(const std::string& path, const std::vector<PixelRecord>& records);

// curves: the PNG file names of the representatives, in the same order.
void WriteSummary(const std::string& path, const StatsRun& run, const std::vector<PixelRecord>& records,
                  const std::vector<Representative>& representatives, const std::vector<std::string>& curves);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_STATS_REPORT_H_
