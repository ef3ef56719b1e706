#include "src/eval/kitti_report.h"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "src/io/json_writer.h"

namespace zdepth {
namespace {

std::string Printf(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Header(const std::vector<std::string>& names, int width = 10) {
  std::string line;
  for (std::size_t i = 0; i < names.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%*s", width, names[i].c_str());
    line += (i ? ", " : "") + std::string(buf);
  }
  return line + "\n";
}

const double kNaN = std::nan("");

}  // namespace

std::string FormatResultsTable(const EvaluationSummary& s) {
  const DepthErrors& e = s.errors;
  std::string row = Printf("%10.4f", e.abs_rel) + ", " + Printf("%10.4f", e.sq_rel);
  for (double v : {e.rms, e.log_rms, s.has_d1 ? s.d1_all : kNaN, e.a1, e.a2, e.a3}) row += ", " + Printf("%10.3f", v);
  return Header({"abs_rel", "sq_rel", "rms", "log_rms", "d1_all", "a1", "a2", "a3"}) + row + "\n";
}

std::string FormatConfidenceTable(const EvaluationSummary& s) {
  if (!s.has_confidence) return "";
  std::vector<std::string> names;
  std::string row;
  for (int m = 0; m < kSparsificationMetricCount; ++m) {
    const std::string name = SparsificationMetricName(static_cast<SparsificationMetric>(m));
    names.push_back(name + "_ause");
    names.push_back(name + "_aurg");
    const MetricSparsification& r = s.sparsification.metric[m];
    row += (m ? ", " : "") + Printf("%12.4f", r.ause) + ", " + Printf("%12.4f", r.aurg);
  }
  if (s.has_d1) {
    names.push_back("d1_auc");
    names.push_back("d1_opt_auc");
    row += ", " + Printf("%12.4f", s.d1_auc) + ", " + Printf("%12.4f", s.d1_optimal_auc);
  }
  return Header(names, 12) + row + "\n";
}

std::string MetricsJson(const EvaluationRun& run, const EvaluationSummary& s) {
  const DepthErrors& e = s.errors;
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["split"] = run.split;
  j["images"] = s.images;
  j["abs_rel"] = e.abs_rel;
  j["sq_rel"] = e.sq_rel;
  j["rms"] = e.rms;
  j["log_rms"] = e.log_rms;
  j["a1"] = e.a1;
  j["a2"] = e.a2;
  j["a3"] = e.a3;
  if (s.has_d1) {
    j["d1_all"] = s.d1_all;
  } else {
    j["d1_all"] = nullptr;
  }
  if (s.has_confidence) {
    nlohmann::ordered_json c = nlohmann::ordered_json::object();
    for (int m = 0; m < kSparsificationMetricCount; ++m) {
      const MetricSparsification& r = s.sparsification.metric[m];
      nlohmann::ordered_json figures = nlohmann::ordered_json::object();
      figures["ause"] = r.ause;
      figures["aurg"] = r.aurg;
      figures["aurg_sampled"] = r.aurg_sampled;
      c[SparsificationMetricName(static_cast<SparsificationMetric>(m))] = figures;
    }
    if (s.has_d1) {
      nlohmann::ordered_json d1 = nlohmann::ordered_json::object();
      d1["auc"] = s.d1_auc;
      d1["optimal_auc"] = s.d1_optimal_auc;
      c["d1"] = d1;
    }
    c["steps"] = run.steps;
    c["seed"] = run.seed;
    j["confidence"] = c;
  }
  nlohmann::ordered_json protocol = nlohmann::ordered_json::object();
  protocol["predicted_disp_path"] = run.predictions;
  protocol["predicted_conf_path"] = run.confidence;
  protocol["gt_path"] = run.gt_path;
  protocol["test_list"] = run.list;
  protocol["min_depth"] = run.min_depth;
  protocol["max_depth"] = run.max_depth;
  protocol["crop"] = run.crop;
  protocol["d1_rule"] = run.d1_rule;
  protocol["kitti_focal"] = run.kitti_focal;
  protocol["kitti_baseline"] = run.kitti_baseline;
  protocol["velodyne_depth"] = run.velodyne_depth;
  j["protocol"] = protocol;
  return JsonText(j);
}

std::string PerImageCsvHeader(bool with_confidence, bool with_d1) {
  std::string h = "index,name,pixels,abs_rel,sq_rel,rms,log_rms,d1_all,a1,a2,a3";
  if (with_confidence) {
    for (int m = 0; m < kSparsificationMetricCount; ++m) {
      const std::string name = SparsificationMetricName(static_cast<SparsificationMetric>(m));
      h += "," + name + "_ause," + name + "_aurg";
    }
    if (with_d1) h += ",d1_auc,d1_optimal_auc";
  }
  return h + "\n";
}

std::string PerImageCsvRow(std::size_t index, const std::string& name, const ImageEvaluation& e) {
  std::string row = std::to_string(index) + "," + CsvField(name) + "," + std::to_string(e.pixels);
  const DepthErrors& d = e.errors;
  for (double v : {d.abs_rel, d.sq_rel, d.rms, d.log_rms}) row += "," + Printf("%.8g", v);
  row += "," + (e.has_d1 ? Printf("%.8g", e.d1_all) : std::string());
  for (double v : {d.a1, d.a2, d.a3}) row += "," + Printf("%.8g", v);
  if (e.has_confidence) {
    for (const MetricSparsification& m : e.sparsification.metric) row += "," + Printf("%.8g", m.ause) + "," + Printf("%.8g", m.aurg);
    if (e.has_d1) row += "," + Printf("%.8g", e.d1_auc.auc) + "," + Printf("%.8g", e.d1_auc.optimal_auc);
  }
  return row + "\n";
}

std::string SparsificationCsv(const EvaluationSummary& s) {
  std::string out = "step,removed";
  for (int m = 0; m < kSparsificationMetricCount; ++m) {
    const std::string name = SparsificationMetricName(static_cast<SparsificationMetric>(m));
    out += "," + name + "_model," + name + "_oracle," + name + "_random";
  }
  out += ",d1_density,d1_rate,d1_optimal_rate\n";
  const std::size_t points = s.sparsification.metric[0].model.size();
  for (std::size_t k = 0; k < points; ++k) {
    out += std::to_string(k) + "," + Printf("%.4f", static_cast<double>(k) / (points - 1));
    for (const MetricSparsification& m : s.sparsification.metric) {
      out += "," + Printf("%.8g", m.model[k]) + "," + Printf("%.8g", m.oracle[k]) + "," + Printf("%.8g", m.random[k]);
    }
    // The ROC has S points at densities k / S, k = 1..S: row k holds density k / S.
    if (k >= 1 && k <= s.d1_roc.size()) {
      out += "," + Printf("%.4f", static_cast<double>(k) / s.d1_roc.size()) + "," + Printf("%.8g", s.d1_roc[k - 1]) +
             "," + Printf("%.8g", s.d1_optimal_roc[k - 1]);
    } else {
      out += ",,,";
    }
    out += "\n";
  }
  return out;
}

}  // namespace zdepth
