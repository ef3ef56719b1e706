#ifndef ZDEPTH_SRC_PLOT_LINE_PLOT_H_
#define ZDEPTH_SRC_PLOT_LINE_PLOT_H_

// Line plots drawn with OpenCV (no external plotting tool): a panel with a frame, grid,
// ticks labelled with numbers, axis labels, a title, any number of curves, vertical
// markers (e.g. the GT disparity) and a legend below the axes. Experiments compose
// panels side by side on one canvas and write it with cv::imwrite.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace zdepth {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;  // same length as x
  cv::Scalar colour;      // BGR
  int thickness = 2;
  bool mark_minimum = false;  // a dot at the first smallest y
};

// A dashed vertical line at x with a label at its top.
struct PlotMarker {
  double x = 0.0;
  std::string label;
  cv::Scalar colour;
};

struct PlotPanel {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
};

// "Nice" tick positions covering [lo, hi]: step = {1, 2, 5} x 10^k nearest to
// (hi - lo) / target_count, ticks = the multiples of step inside [lo, hi].
// Requires lo < hi and target_count >= 1.
std::vector<double> NiceTicks(double lo, double hi, int target_count);

// A tick value printed with as many decimals as the tick step needs (0 for step >= 1).
std::string TickLabel(double value, double step);

// Draws panel into the area of canvas (CV_8UC3); the axes' ranges are those of the
// data and markers, the y range padded by 5 % on both sides.
void DrawPanel(cv::Mat& canvas, const cv::Rect& area, const PlotPanel& panel);

// A white CV_8UC3 canvas with panels laid out left to right, each panel_width wide.
cv::Mat DrawPanelsSideBySide(const std::vector<PlotPanel>& panels, int panel_width, int height);

// Distinct BGR colours for up to 8 series, in a fixed order.
cv::Scalar SeriesColour(int index);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_PLOT_LINE_PLOT_H_
