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
  double gt_scale = 1.0;   // stored GT value per px at full size: the GT's quantum is 1 / gt_scale
  // A pooled run over several pairs (src/landscape/pooled_landscape.h); pair_names is
  // empty for a single pair, and `pixels` is then the pooled total.
  std::vector<std::string> pair_names;
  int pixels_per_pair = 0;
  size_t pairs_available = 0;
  std::string pair_source;  // the folder the ids were listed from
};

void WriteStatsJson(const std::string& path, const StatsRun& run, const std::vector<PixelRecord>& records);

// Pooled runs (non-empty pair_names) get a last column `pair` with the record's pair name.
void WritePixelsCsv(const std::string& path, const std::vector<PixelRecord>& records,
                    const std::vector<std::string>& pair_names = {});

// curves: the PNG file names of the representatives, in the same order.
void WriteSummary(const std::string& path, const StatsRun& run, const std::vector<PixelRecord>& records,
                  const std::vector<Representative>& representatives, const std::vector<std::string>& curves);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_STATS_REPORT_H_
