#include "experiments/optimize_disparity/report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/eval/disparity_metrics_json.h"
#include "src/io/disparity_png.h"
#include "src/io/json_writer.h"
#include "src/viz/colour_maps.h"

namespace zdepth {
namespace {

std::string Number(double v, int digits = 4) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::ofstream OpenOut(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  return out;
}

void WriteImage(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw std::runtime_error("cannot write '" + path + "'");
}

std::string MetricsRow(const std::string& label, const DisparityMetrics& m, const std::string& seconds) {
  std::ostringstream o;
  o << "| " << label << " | " << Number(m.bad1, 2) << " | " << Number(m.bad2, 2) << " | " << Number(m.bad4, 2)
    << " | " << Number(m.avgerr, 2) << " | " << Number(m.rms, 2) << " | " << Number(m.a90, 2) << " | "
    << Number(m.density, 3) << " |" << seconds << "\n";
  return o.str();
}

const char* kHeader =
    "| method | bad1 % | bad2 % | bad4 % | avgerr px | rms px | a90 px | density |";
const char* kRule = "|---|---|---|---|---|---|---|---|";

}  // namespace

void WriteSummaryJson(const std::string& path, const RunDescription& run,
                      const std::vector<MethodResult>& methods) {
  nlohmann::ordered_json summary = nlohmann::ordered_json::object();
  summary["image"] = run.image;
  summary["scale"] = run.scale;
  nlohmann::ordered_json by_method = nlohmann::ordered_json::object();
  for (const MethodResult& m : methods) {
    // With GT: "all" and "nonocc" as every program writes DisparityMetrics
    // (src/eval/disparity_metrics_json.h); then the method's time.
    nlohmann::ordered_json method = nlohmann::ordered_json::object();
    if (m.evaluation) method = *m.evaluation;
    method["seconds"] = m.seconds;
    by_method[m.key] = method;
  }
  summary["methods"] = by_method;
  WriteJsonFile(path, summary);
}

void WriteSummaryMarkdown(const std::string& path, const RunDescription& run,
                          const std::vector<MethodResult>& methods,
                          const DisparityOptimizerResult& ours) {
  std::ofstream out = OpenOut(path);
  out << "# optimize_disparity: " << run.image << " at scale " << Number(run.scale, 3) << " (" << run.width
      << "x" << run.height << ")\n\n";
  out << "Command: `" << run.command << "`\n\n";
  out << "Disparity range [0, " << Number(run.max_disparity, 1) << "] px (" << run.max_disparity_source
      << "), the same for every method.\n\n";
  const bool evaluated = !methods.empty() && methods[0].evaluation.has_value();
  if (evaluated) {
    for (int set = 0; set < 2; ++set) {
      out << "## " << (set == 0 ? "All GT-valid pixels" : "Non-occluded GT-valid pixels") << "\n\n";
      out << kHeader << (set == 0 ? " seconds |" : "") << "\n" << kRule << (set == 0 ? "---|" : "") << "\n";
      for (const MethodResult& m : methods) {
        const DisparityMetrics& metrics = set == 0 ? m.evaluation->all : m.evaluation->nonocc;
        out << MetricsRow(m.label, metrics, set == 0 ? " " + Number(m.seconds, 2) + " |" : "");
      }
      out << "\n";
    }
    out << "## GT-valid pixels with x >= " << run.computed_from_column
        << " (the columns where OpenCV's matchers compute a disparity at all)\n\n"
        << kHeader << "\n" << kRule << "\n";
    for (const MethodResult& m : methods)
      if (m.computed_columns) out << MetricsRow(m.label, *m.computed_columns, "");
    out << "\nbad_t: % of pixels with |d - gt| > t px or no value; avgerr, rms, a90 over pixels with a "
           "value; density: fraction with a value. Non-occluded: visible in the right view by the "
           "GT's left-right ordering (src/eval/disparity_metrics.h).\n\n";
  } else {
    out << "No ground truth given: disparities and pictures only.\n\n| method | seconds |\n|---|---|\n";
    for (const MethodResult& m : methods) out << "| " << m.label << " | " << Number(m.seconds, 2) << " |\n";
    out << "\n";
  }
  out << "## Ceres optimisation per level (paper's objective L_total, Eq. 2; term means after the level, "
         "L_DS and L_DC in the run's disparity unit)\n\n"
      << "| level | size | patch | max_d px | L_total after search | L_total after Ceres | L_PM | L_VR | "
         "L_DS | L_DC | iterations (all rounds) | rounds | search s | Ceres s |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const LevelReport& r : ours.levels) {
    const PaperObjective& end = r.refined ? r.solve.after : r.after_search;
    out << "| " << r.level << " | " << r.width << "x" << r.height << " | " << r.patch_size << " | "
        << Number(r.max_disparity, 1) << " | " << Number(r.after_search.total, 5) << " | "
        << (r.refined ? Number(r.solve.after.total, 5) : "-");
    for (int k = 0; k < kTermKinds; ++k) out << " | " << Number(end.term[k], 5);
    out << " | " << (r.refined ? std::to_string(r.solve.iterations) : "-") << " | "
        << (r.refined ? std::to_string(r.solve.full_reports.size()) : "-") << " | "
        << Number(r.search_seconds, 2) << " | " << (r.refined ? Number(r.solve.seconds, 2) : "-") << " |\n";
  }
  out << "\nOptimiser: " << run.optimizer_settings << "\n\nBaselines: " << run.baseline_settings << "\n";
}

void WriteMethodPictures(const std::string& dir, const MethodResult& method, const Image* gt,
                         const Image* visible, double max_disparity) {
  WriteDisparityPng(dir + "/disp_" + method.key + ".png", method.disparity);
  WriteImage(dir + "/colour_" + method.key + ".png", ColourDisparity(method.disparity, max_disparity));
  if (gt != nullptr && visible != nullptr) {
    WriteImage(dir + "/error_" + method.key + ".png", ColourDisparityError(method.disparity, *gt, *visible));
  }
}

void WriteCeresReports(const std::string& dir, const DisparityOptimizerResult& ours) {
  for (const LevelReport& r : ours.levels) {
    if (!r.refined) continue;
    std::ofstream out = OpenOut(dir + "/ceres_level" + std::to_string(r.level) + ".txt");
    for (std::size_t round = 0; round < r.solve.full_reports.size(); ++round) {
      out << "=== level " << r.level << ", round " << round + 1 << " (L_DC taps re-picked after it: "
          << r.solve.rebuilt_taps[round] << ") ===\n"
          << r.solve.full_reports[round] << "\n";
    }
  }
}

void WriteCsv(const std::string& dir, const std::vector<MethodResult>& methods,
              const DisparityOptimizerResult& ours) {
  std::ofstream metrics = OpenOut(dir + "/metrics.csv");
  metrics << "method,set,bad1,bad2,bad4,avgerr,rms,a90,density,seconds\n";
  for (const MethodResult& m : methods) {
    if (!m.evaluation) continue;
    const std::pair<const char*, const DisparityMetrics*> sets[3] = {
        {"all", &m.evaluation->all}, {"nonocc", &m.evaluation->nonocc}, {"computed_columns", &*m.computed_columns}};
    for (const auto& [name, x] : sets) {
      metrics << m.key << "," << name << "," << Number(x->bad1) << "," << Number(x->bad2) << "," << Number(x->bad4)
              << "," << Number(x->avgerr) << "," << Number(x->rms) << "," << Number(x->a90) << ","
              << Number(x->density) << "," << Number(m.seconds, 3) << "\n";
    }
  }
  std::ofstream levels = OpenOut(dir + "/levels.csv");
  levels << "level,width,height,patch,max_disparity,objective_after_search,objective_after_ceres,"
            "L_PM,L_VR,L_DS,L_DC,iterations,rounds,search_seconds,ceres_seconds\n";
  for (const LevelReport& r : ours.levels) {
    const PaperObjective& end = r.refined ? r.solve.after : r.after_search;
    levels << r.level << "," << r.width << "," << r.height << "," << r.patch_size << ","
           << Number(r.max_disparity, 2) << "," << Number(r.after_search.total, 6) << ","
           << (r.refined ? Number(r.solve.after.total, 6) : "") ;
    for (int k = 0; k < kTermKinds; ++k) levels << "," << Number(end.term[k], 6);
    levels << "," << (r.refined ? r.solve.iterations : 0) << "," << (r.refined ? r.solve.full_reports.size() : 0)
           << "," << Number(r.search_seconds, 3) << "," << (r.refined ? Number(r.solve.seconds, 3) : "") << "\n";
  }
}

}  // namespace zdepth
