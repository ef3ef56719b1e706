#include "experiments/evaluate_kitti/sparsification_plot.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "src/plot/line_plot.h"

namespace zdepth {
namespace {

constexpr int kPanelWidth = 520;
constexpr int kPanelHeight = 440;

PlotSeries Curve(const std::string& label, const std::vector<double>& y, int colour) {
  PlotSeries s;
  s.label = label;
  s.y = y;
  for (std::size_t k = 0; k < y.size(); ++k) s.x.push_back(static_cast<double>(k) / (y.size() - 1));
  s.colour = SeriesColour(colour);
  return s;
}

std::string Fixed4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

}  // namespace

void WriteSparsificationPlot(const std::string& path, const EvaluationSummary& summary) {
  std::vector<PlotPanel> panels;
  const char* y_labels[kSparsificationMetricCount] = {"abs_rel", "rmse (m)", "1 - a1 (outlier rate)"};
  for (int m = 0; m < kSparsificationMetricCount; ++m) {
    const MetricSparsification& r = summary.sparsification.metric[m];
    PlotPanel p;
    p.title = SparsificationMetricName(static_cast<SparsificationMetric>(m)) + ": AUSE " +
              Fixed4(r.ause) + ", AURG " + Fixed4(r.aurg);
    p.x_label = "fraction of pixels removed";
    p.y_label = y_labels[m];
    p.series = {Curve("confidence", r.model, 0), Curve("oracle", r.oracle, 1), Curve("random", r.random, 2)};
    panels.push_back(p);
  }
  if (summary.has_d1 && !summary.d1_roc.empty()) {
    PlotPanel p;
    p.title = "D1: AUC " + Fixed4(summary.d1_auc) + ", optimum " + Fixed4(summary.d1_optimal_auc);
    p.x_label = "density (most confident pixels kept)";
    p.y_label = "D1 rate";
    PlotSeries roc, optimal;
    roc.label = "confidence";
    roc.colour = SeriesColour(0);
    optimal.label = "optimal";
    optimal.colour = SeriesColour(1);
    const std::size_t n = summary.d1_roc.size();
    for (std::size_t k = 1; k <= n; ++k) {
      const double density = static_cast<double>(k) / n;
      roc.x.push_back(density);
      roc.y.push_back(summary.d1_roc[k - 1]);
      optimal.x.push_back(density);
      optimal.y.push_back(summary.d1_optimal_roc[k - 1]);
    }
    p.series = {roc, optimal};
    panels.push_back(p);
  }
  const cv::Mat canvas = DrawPanelsSideBySide(panels, kPanelWidth, kPanelHeight);
  if (!cv::imwrite(path, canvas, {cv::IMWRITE_PNG_COMPRESSION, 9})) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace zdepth
