#ifndef ZDEPTH_SRC_EVAL_DISPARITY_METRICS_JSON_H_
#define ZDEPTH_SRC_EVAL_DISPARITY_METRICS_JSON_H_

// The one JSON form of the disparity metrics (src/eval/disparity_metrics.h), used by every
// program that writes them: optimize_disparity's summary.json ("methods".<m>.all / .nonocc)
// and evaluate_disparity's metrics.json (all / nonocc). The keys, in this order:
//   "bad0.5", "bad1", "bad2", "bad4"   percent of the evaluated pixels
//   "avgerr", "rms", "a90"             px, over the pixels with a value (null if none has)
//   "density"                          fraction of the evaluated pixels with a value
//   "pixels", "pixels_with_value"      the counts (integers)
// A non-finite figure is written as null (src/io/json_writer.h). "bad0.5" holds a '.', so a
// reader reaches it through JsonDocument::value() rather than a dotted path.

#include <nlohmann/json.hpp>

#include "src/eval/disparity_metrics.h"

namespace zdepth {

// nlohmann's customisation point, found by argument-dependent lookup:
// nlohmann::ordered_json j = metrics;
void to_json(nlohmann::ordered_json& j, const DisparityMetrics& m);

// {"all": <metrics>, "nonocc": <metrics>, or null when no pixel is non-occluded}.
void to_json(nlohmann::ordered_json& j, const DisparityEvaluation& e);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_DISPARITY_METRICS_JSON_H_
