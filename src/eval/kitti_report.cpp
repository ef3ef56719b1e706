#include "src/eval/kitti_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace zdepth {
namespace {

std::string Printf(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Full precision for files; null for what is not a number.
std::string JsonNumber(double v) { return std::isfinite(v) ? Printf("%.10g", v) : "null"; }

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += Printf("\\u%04x", static_cast<unsigned char>(c));
      continue;
    }
    out += c;
  }
  return out + "\"";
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
  std::ostringstream o;
  const DepthErrors& e = s.errors;
  o << "{\n  \"split\": " << JsonString(run.split) << ",\n  \"images\": " << s.images
    << ",\n  \"abs_rel\": " << JsonNumber(e.abs_rel) << ",\n  \"sq_rel\": " << JsonNumber(e.sq_rel)
    << ",\n  \"rms\": " << JsonNumber(e.rms) << ",\n  \"log_rms\": " << JsonNumber(e.log_rms)
    << ",\n  \"a1\": " << JsonNumber(e.a1) << ",\n  \"a2\": " << JsonNumber(e.a2) << ",\n  \"a3\": " << JsonNumber(e.a3)
    << ",\n  \"d1_all\": " << (s.has_d1 ? JsonNumber(s.d1_all) : "null");
  if (s.has_confidence) {
    o << ",\n  \"confidence\": {";
    for (int m = 0; m < kSparsificationMetricCount; ++m) {
      const MetricSparsification& r = s.sparsification.metric[m];
      o << (m ? "," : "") << "\n    " << JsonString(SparsificationMetricName(static_cast<SparsificationMetric>(m)))
        << ": {\"ause\": " << JsonNumber(r.ause) << ", \"aurg\": " << JsonNumber(r.aurg)
        << ", \"aurg_sampled\": " << JsonNumber(r.aurg_sampled) << "}";
    }
    if (s.has_d1) {
      o << ",\n    \"d1\": {\"auc\": " << JsonNumber(s.d1_auc) << ", \"optimal_auc\": " << JsonNumber(s.d1_optimal_auc)
        << "}";
    }
    o << ",\n    \"steps\": " << run.steps << ",\n    \"seed\": " << run.seed << "\n  }";
  }
  o << ",\n  \"protocol\": {\"predicted_disp_path\": " << JsonString(run.predictions)
    << ", \"predicted_conf_path\": " << JsonString(run.confidence) << ", \"gt_path\": " << JsonString(run.gt_path)
    << ", \"test_list\": " << JsonString(run.list) << ", \"min_depth\": " << JsonNumber(run.min_depth)
    << ", \"max_depth\": " << JsonNumber(run.max_depth) << ", \"crop\": " << JsonString(run.crop)
    << ", \"d1_rule\": " << JsonString(run.d1_rule) << ", \"kitti_focal\": " << JsonNumber(run.kitti_focal)
    << ", \"kitti_baseline\": " << JsonNumber(run.kitti_baseline)
    << ", \"velodyne_depth\": " << JsonString(run.velodyne_depth) << "}\n}\n";
  return o.str();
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
