#ifndef ZDEPTH_SRC_EVAL_KITTI_REPORT_H_
#define ZDEPTH_SRC_EVAL_KITTI_REPORT_H_

// What evaluate_kitti prints and writes, in formats other tools can read:
//  - the results table in the layout of monodepth's evaluate_kitti.py: a header of the eight
//    names, each right-aligned in 10 characters and separated by ", ", and one row of the
//    means with abs_rel and sq_rel as %10.4f and the other six as %10.3f
//    (d1_all is "nan" where the split has none: the script prints 0.000 there because it
//    never computes it);
//  - the confidence table (AUSE / AURG per metric, D1 AUC and its optimum), the same style
//    in 12 characters (the names are longer), %12.4f;
//  - metrics.json (the one writer of an evaluation's summary, src/io/json_writer.h: keys in
//    this order, round-trip precision, null for a non-finite figure): split, images, every
//    figure under the keys abs_rel, sq_rel, rms, log_rms, a1, a2, a3, d1_all (null where
//    none), and with a confidence confidence.{abs_rel,rmse,a1}.{ause,aurg,aurg_sampled},
//    confidence.d1.{auc,optimal_auc}, confidence.steps and confidence.seed; then protocol;
//  - per_image.csv: one row per test image.

#include <string>
#include <vector>

#include "src/eval/kitti_evaluation.h"

namespace zdepth {

// The protocol settings written into metrics.json next to the figures.
struct EvaluationRun {
  std::string split;
  std::string predictions;
  std::string confidence;  // empty: none
  std::string gt_path;
  std::string list;
  std::string crop;
  std::string d1_rule;
  double min_depth = 0.0;
  double max_depth = 0.0;
  double kitti_focal = 0.0;  // 0 = the width table
  double kitti_baseline = 0.0;
  std::string velodyne_depth;
  int steps = 0;
  unsigned long long seed = 0;
};

std::string FormatResultsTable(const EvaluationSummary& summary);
std::string FormatConfidenceTable(const EvaluationSummary& summary);
// metrics.json's text (JsonText: two-space indentation, a final newline).
std::string MetricsJson(const EvaluationRun& run, const EvaluationSummary& summary);

std::string PerImageCsvHeader(bool with_confidence, bool with_d1);
std::string PerImageCsvRow(std::size_t index, const std::string& name, const ImageEvaluation& e);

// sparsification.csv: step, removed fraction, then for each metric the model, oracle and
// random mean curves, then the D1 ROC density, mean rate and mean optimal rate (empty
// where none).
std::string SparsificationCsv(const EvaluationSummary& summary);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_KITTI_REPORT_H_
