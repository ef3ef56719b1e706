#include "experiments/loss_landscape/curve_report.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "src/io/stereo_pair.h"
#include "src/landscape/curve_shape.h"
#include "src/landscape/landscape_statistics.h"
#include "src/plot/line_plot.h"

namespace zdepth {
namespace {

constexpr int kPanelWidth = 720;
constexpr int kPanelHeight = 560;

std::string Stem(const CurveRequest& r) {
  return "curve_" + std::to_string(r.x) + "_" + std::to_string(r.y);
}

void WriteCsv(const std::string& path, const DisparitySweep& sweep, const LossCurves& curves) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write '" + path + "'");
  out << "d";
  for (const std::string& name : LossNames()) out << "," << name;
  out << "\n";
  char cell[32];
  for (int i = 0; i < sweep.count; ++i) {
    std::snprintf(cell, sizeof cell, "%.2f", sweep.at(i));
    out << cell;
    for (int l = 0; l < kNumLosses; ++l) {
      std::snprintf(cell, sizeof cell, ",%.6f", curves[l][i]);
      out << cell;
    }
    out << "\n";
  }
  if (!out) throw InputError("error while writing '" + path + "'");
}

PlotSeries Series(const DisparitySweep& sweep, const std::vector<double>& y, int loss, int colour) {
  PlotSeries s;
  s.label = LossNames()[loss];
  for (int i = 0; i < sweep.count; ++i) s.x.push_back(sweep.at(i));
  s.y = y;
  s.colour = SeriesColour(colour);
  s.thickness = loss == kZnccMultiScale ? 3 : 2;
  s.mark_minimum = true;
  return s;
}

std::string Title(const CurveRequest& r, const std::string& what) {
  std::ostringstream t;
  if (!r.caption.empty()) t << r.caption << ": ";
  t << what << " at (" << r.x << ", " << r.y << ")";
  return t.str();
}

void WritePlot(const std::string& path, const DisparitySweep& sweep, const LossCurves& curves,
               const CurveRequest& r) {
  PlotPanel zncc, l1;
  zncc.title = Title(r, "ZNCC patch loss");
  zncc.x_label = "disparity d (px, " + r.image_name + ")";
  zncc.y_label = "L_PM = (1 - C_ZNCC) / 2";
  for (int l = kZncc5; l <= kZnccMultiScale; ++l) zncc.series.push_back(Series(sweep, curves[l], l, l - kZncc5));
  l1.title = Title(r, "photometric L1 loss");
  l1.x_label = zncc.x_label;
  l1.y_label = "|I_l(x,y) - I_r(x-d,y)|";
  l1.series.push_back(Series(sweep, curves[kL1], kL1, 5));
  if (r.gt > 0.0) {
    char label[48];
    std::snprintf(label, sizeof label, "GT %.2f", r.gt);
    for (PlotPanel* p : {&zncc, &l1}) p->markers.push_back({r.gt, label, cv::Scalar(60, 60, 60)});
  }
  const cv::Mat canvas = DrawPanelsSideBySide({zncc, l1}, kPanelWidth, kPanelHeight);
  if (!cv::imwrite(path, canvas, {cv::IMWRITE_PNG_COMPRESSION, 9})) throw InputError("cannot write '" + path + "'");
}

void PrintShapes(const DisparitySweep& sweep, const LossCurves& curves, const CurveRequest& r) {
  std::printf("pixel (%d, %d)", r.x, r.y);
  if (r.gt > 0.0) std::printf(", GT disparity %.2f px", r.gt);
  std::printf(", sweep %.2f..%.2f step %.2f (%d samples)\n", sweep.d_min, sweep.d_last(), sweep.step, sweep.count);
  std::printf("  %-8s %9s %9s %13s %12s\n", "loss", "argmin_d", "min_loss", "local_minima",
              r.gt > 0.0 ? "gt_basin_px" : "");
  for (int l = 0; l < kNumLosses; ++l) {
    const CurveShape s = AnalyseCurve(curves[l], sweep, r.gt);
    std::printf("  %-8s %9.2f %9.4f %13d", LossNames()[l].c_str(), s.argmin_d, curves[l][ArgMin(curves[l])],
                s.local_minima);
    if (r.gt > 0.0) std::printf(" %12.2f", s.basin_width);
    std::printf("\n");
  }
}

}  // namespace

std::string WriteCurveReport(const LandscapeImages& images, const DisparitySweep& sweep,
                             const CurveRequest& request, const std::string& out_dir) {
  const LossCurves curves = EvaluateCurves(images, request.x, request.y, sweep);
  const std::string stem = out_dir + "/" + Stem(request);
  WriteCsv(stem + ".csv", sweep, curves);
  WritePlot(stem + ".png", sweep, curves, request);
  PrintShapes(sweep, curves, request);
  std::printf("  wrote %s.csv, %s.png\n", stem.c_str(), stem.c_str());
  return stem + ".png";
}

}  // namespace zdepth
