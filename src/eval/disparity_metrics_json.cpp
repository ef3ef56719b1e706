#include "src/eval/disparity_metrics_json.h"

namespace zdepth {

void to_json(nlohmann::ordered_json& j, const DisparityMetrics& m) {
  j = nlohmann::ordered_json::object();
  j["bad0.5"] = m.bad05;
  j["bad1"] = m.bad1;
  j["bad2"] = m.bad2;
  j["bad4"] = m.bad4;
  j["avgerr"] = m.avgerr;
  j["rms"] = m.rms;
  j["a90"] = m.a90;
  j["density"] = m.density;
  j["pixels"] = m.evaluated;
  j["pixels_with_value"] = m.with_value;
}

void to_json(nlohmann::ordered_json& j, const DisparityEvaluation& e) {
  j = nlohmann::ordered_json::object();
  j["all"] = e.all;
  if (e.nonocc.evaluated > 0) {
    j["nonocc"] = e.nonocc;
  } else {
    j["nonocc"] = nullptr;
  }
}

}  // namespace zdepth
