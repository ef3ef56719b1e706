#ifndef ZDEPTH_EXPERIMENTS_OPTIMIZE_DISPARITY_REPORT_H_
#define ZDEPTH_EXPERIMENTS_OPTIMIZE_DISPARITY_REPORT_H_

// What optimize_disparity writes into its output folder: summary.json, summary.md,
// metrics.csv, levels.csv, per method disp_<m>.png (16-bit, KITTI convention),
// colour_<m>.png and error_<m>.png, the GT's pictures, and Ceres' FullReport of every
// solve (ceres_level<k>.txt).

#include <optional>
#include <string>
#include <vector>

#include "src/eval/disparity_metrics.h"
#include "src/image/image.h"
#include "src/optimize/coarse_to_fine.h"

namespace zdepth {

struct MethodResult {
  std::string key;    // summary.json key and file suffix: ceres, sgbm, sgbm_wls, bm
  std::string label;  // table row
  Image disparity;    // px, 0 = no value
  double seconds = 0.0;
  std::optional<DisparityEvaluation> evaluation;  // when GT is given
  std::optional<DisparityMetrics> computed_columns;  // GT pixels with x >= numDisparities
};

struct RunDescription {
  std::string image;
  double scale = 1.0;
  int width = 0, height = 0;
  double max_disparity = 0.0;
  std::string max_disparity_source;  // "flag" or how it was estimated
  std::string command;
  std::string optimizer_settings;
  std::string baseline_settings;
  int computed_from_column = 0;  // OpenCV's numDisparities
};

void WriteSummaryJson(const std::string& path, const RunDescription& run,
                      const std::vector<MethodResult>& methods);

void WriteSummaryMarkdown(const std::string& path, const RunDescription& run,
                          const std::vector<MethodResult>& methods,
                          const DisparityOptimizerResult& ours);

// disp_<key>.png, colour_<key>.png and, with GT, error_<key>.png.
void WriteMethodPictures(const std::string& dir, const MethodResult& method, const Image* gt,
                         const Image* visible, double max_disparity);

void WriteCeresReports(const std::string& dir, const DisparityOptimizerResult& ours);

// metrics.csv: method,set,bad1,bad2,bad4,avgerr,rms,a90,density,seconds (set: all, nonocc,
// computed_columns); levels.csv: the per-level objective, iterations and times.
void WriteCsv(const std::string& dir, const std::vector<MethodResult>& methods,
              const DisparityOptimizerResult& ours);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_OPTIMIZE_DISPARITY_REPORT_H_
