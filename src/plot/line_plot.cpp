#include "src/plot/line_plot.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace zdepth {
namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickFont = 0.45;
constexpr double kLabelFont = 0.55;
constexpr double kTitleFont = 0.6;

// Space around the axes inside a panel's area, in pixels.
constexpr int kLeftMargin = 78;
constexpr int kRightMargin = 22;
constexpr int kTopMargin = 54;
constexpr int kAxisLabelsHeight = 72;  // below the axes: tick labels and the x label, then the legend
constexpr int kLegendRowHeight = 24;
constexpr int kLegendEntryGap = 22;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

// Maps data coordinates into the plot rectangle (y grows upwards).
struct Axes {
  cv::Rect box;
  Range x, y;
  cv::Point ToPixel(double vx, double vy) const {
    const double u = (vx - x.lo) / (x.hi - x.lo), v = (vy - y.lo) / (y.hi - y.lo);
    return {box.x + static_cast<int>(std::lround(u * box.width)),
            box.y + box.height - static_cast<int>(std::lround(v * box.height))};
  }
};

cv::Size TextSize(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

// The legend's entries [line sample] label, wrapped into rows as wide as the panel's area
// minus the left margin; MakeAxes reserves their height, DrawLegend draws them there.
struct LegendSlot {
  int x = 0;    // from the left end of a row
  int row = 0;
};
std::vector<LegendSlot> LayOutLegend(const PlotPanel& panel, int row_width) {
  std::vector<LegendSlot> slots;
  int x = 0, row = 0;
  for (const PlotSeries& s : panel.series) {
    const int width = 34 + TextSize(s.label, kLabelFont).width + kLegendEntryGap;
    if (x + width > row_width && x > 0) {
      x = 0;
      ++row;
    }
    slots.push_back({x, row});
    x += width;
  }
  return slots;
}
int LegendRows(const PlotPanel& panel, int row_width) {
  const std::vector<LegendSlot> slots = LayOutLegend(panel, row_width);
  return slots.empty() ? 0 : slots.back().row + 1;
}

void PutText(cv::Mat& canvas, const std::string& text, cv::Point origin, double scale,
             const cv::Scalar& colour = kBlack, int thickness = 1) {
  cv::putText(canvas, text, origin, kFont, scale, colour, thickness, cv::LINE_AA);
}

// Text rotated 90 degrees counter-clockwise, its centre at centre.
void PutVerticalText(cv::Mat& canvas, const std::string& text, cv::Point centre, double scale) {
  const cv::Size size = TextSize(text, scale);
  cv::Mat strip(size.height + 8, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  PutText(strip, text, {2, size.height + 2}, scale);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(centre.x - rotated.cols / 2, centre.y - rotated.rows / 2, rotated.cols, rotated.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, canvas.cols, canvas.rows);
  if (clipped.area() == 0) return;
  rotated(cv::Rect(clipped.x - target.x, clipped.y - target.y, clipped.width, clipped.height))
      .copyTo(canvas(clipped));
}

void DashedVerticalLine(cv::Mat& canvas, int x, int y0, int y1, const cv::Scalar& colour) {
  for (int y = y0; y < y1; y += 12) {
    cv::line(canvas, {x, y}, {x, std::min(y + 7, y1)}, colour, 2, cv::LINE_AA);
  }
}

Axes MakeAxes(const cv::Rect& area, const PlotPanel& panel) {
  Axes axes;
  // Two rows' room at least, so panels with one or two rows keep the same axes.
  const int legend_rows = std::max(2, LegendRows(panel, area.width - kLeftMargin));
  const int bottom_margin = kAxisLabelsHeight + legend_rows * kLegendRowHeight - 8;
  axes.box = cv::Rect(area.x + kLeftMargin, area.y + kTopMargin, area.width - kLeftMargin - kRightMargin,
                      std::max(1, area.height - kTopMargin - bottom_margin));
  for (const PlotSeries& s : panel.series) {
    for (double v : s.x) axes.x.Add(v);
    for (double v : s.y) axes.y.Add(v);
  }
  for (const PlotMarker& m : panel.markers) axes.x.Add(m.x);
  if (!axes.x.valid()) axes.x = {0.0, 1.0};
  if (!axes.y.valid()) axes.y = {0.0, 1.0};
  if (axes.x.hi == axes.x.lo) axes.x = {axes.x.lo - 0.5, axes.x.hi + 0.5};
  const double pad = axes.y.hi > axes.y.lo ? 0.05 * (axes.y.hi - axes.y.lo)
                                           : std::max(1e-3, 0.05 * std::abs(axes.y.lo));
  axes.y = {axes.y.lo - pad, axes.y.hi + pad};
  return axes;
}

void DrawGridAndTicks(cv::Mat& canvas, const Axes& axes) {
  const std::vector<double> xt = NiceTicks(axes.x.lo, axes.x.hi, 8);
  const std::vector<double> yt = NiceTicks(axes.y.lo, axes.y.hi, 6);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  const int bottom = axes.box.y + axes.box.height, left = axes.box.x;
  for (double t : xt) {
    const int px = axes.ToPixel(t, axes.y.lo).x;
    cv::line(canvas, {px, axes.box.y}, {px, bottom}, kGrid, 1);
    cv::line(canvas, {px, bottom}, {px, bottom + 5}, kBlack, 1);
    const std::string label = TickLabel(t, xs);
    const cv::Size size = TextSize(label, kTickFont);
    PutText(canvas, label, {px - size.width / 2, bottom + 8 + size.height}, kTickFont);
  }
  for (double t : yt) {
    const int py = axes.ToPixel(axes.x.lo, t).y;
    cv::line(canvas, {left, py}, {left + axes.box.width, py}, kGrid, 1);
    cv::line(canvas, {left - 5, py}, {left, py}, kBlack, 1);
    const std::string label = TickLabel(t, ys);
    const cv::Size size = TextSize(label, kTickFont);
    PutText(canvas, label, {left - 9 - size.width, py + size.height / 2}, kTickFont);
  }
}

void DrawSeries(cv::Mat& canvas, const Axes& axes, const PlotSeries& s) {
  std::vector<cv::Point> points;
  for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) points.push_back(axes.ToPixel(s.x[i], s.y[i]));
  }
  cv::polylines(canvas, points, false, s.colour, s.thickness, cv::LINE_AA);
  if (s.mark_minimum && !s.y.empty()) {
    const size_t best = std::min_element(s.y.begin(), s.y.end()) - s.y.begin();
    cv::circle(canvas, axes.ToPixel(s.x[best], s.y[best]), s.thickness + 4, s.colour, cv::FILLED, cv::LINE_AA);
    cv::circle(canvas, axes.ToPixel(s.x[best], s.y[best]), s.thickness + 4, kBlack, 1, cv::LINE_AA);
  }
}

void DrawMarkers(cv::Mat& canvas, const Axes& axes, const PlotPanel& panel) {
  for (const PlotMarker& m : panel.markers) {
    const int px = axes.ToPixel(m.x, axes.y.lo).x;
    DashedVerticalLine(canvas, px, axes.box.y, axes.box.y + axes.box.height, m.colour);
    const cv::Size size = TextSize(m.label, kTickFont);
    // Label just above the frame, kept inside the panel.
    const int lx = std::clamp(px - size.width / 2, axes.box.x, axes.box.x + axes.box.width - size.width);
    PutText(canvas, m.label, {lx, axes.box.y - 6}, kTickFont, m.colour);
  }
}

// The legend below the x label, in the rows MakeAxes reserved for it.
void DrawLegend(cv::Mat& canvas, const cv::Rect& area, const Axes& axes, const PlotPanel& panel) {
  const std::vector<LegendSlot> slots = LayOutLegend(panel, area.width - kLeftMargin);
  for (size_t i = 0; i < slots.size(); ++i) {
    const PlotSeries& s = panel.series[i];
    const int x = axes.box.x + slots[i].x;
    const int y = axes.box.y + axes.box.height + kAxisLabelsHeight + slots[i].row * kLegendRowHeight;
    cv::line(canvas, {x, y - 5}, {x + 26, y - 5}, s.colour, std::max(s.thickness, 2) + 1, cv::LINE_AA);
    PutText(canvas, s.label, {x + 34, y}, kLabelFont);
  }
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  assert(lo < hi && target_count >= 1);
  const double raw = (hi - lo) / target_count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double normalised = raw / magnitude;
  const double nice = normalised < 1.5 ? 1.0 : normalised < 3.0 ? 2.0 : normalised < 7.0 ? 5.0 : 10.0;
  const double step = nice * magnitude;
  std::vector<double> ticks;
  // Integer multiples of step, so 0.1 * 3 prints as 0.3 and not 0.30000000000000004.
  const long first = static_cast<long>(std::ceil(lo / step - 1e-9));
  const long last = static_cast<long>(std::floor(hi / step + 1e-9));
  for (long k = first; k <= last; ++k) ticks.push_back(k * step);
  return ticks;
}

std::string TickLabel(double value, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::abs(value) < step * 1e-6 ? 0.0 : value);
  return buffer;
}

void DrawPanel(cv::Mat& canvas, const cv::Rect& area, const PlotPanel& panel) {
  const Axes axes = MakeAxes(area, panel);
  DrawGridAndTicks(canvas, axes);
  // Curves may not paint over the tick labels: draw them clipped to the axes' box.
  cv::Mat inside = canvas(axes.box);
  const Axes local{cv::Rect(0, 0, axes.box.width, axes.box.height), axes.x, axes.y};
  for (const PlotSeries& s : panel.series) DrawSeries(inside, local, s);
  cv::rectangle(canvas, axes.box, kBlack, 1);
  DrawMarkers(canvas, axes, panel);
  const cv::Size title = TextSize(panel.title, kTitleFont, 2);
  PutText(canvas, panel.title, {area.x + (area.width - title.width) / 2, area.y + 24}, kTitleFont, kBlack, 2);
  const cv::Size xl = TextSize(panel.x_label, kLabelFont);
  PutText(canvas, panel.x_label,
          {axes.box.x + (axes.box.width - xl.width) / 2, axes.box.y + axes.box.height + 50}, kLabelFont);
  PutVerticalText(canvas, panel.y_label, {area.x + 16, axes.box.y + axes.box.height / 2}, kLabelFont);
  DrawLegend(canvas, area, axes, panel);
}

cv::Mat DrawPanelsSideBySide(const std::vector<PlotPanel>& panels, int panel_width, int height) {
  cv::Mat canvas(height, panel_width * static_cast<int>(panels.size()), CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < panels.size(); ++i) {
    DrawPanel(canvas, cv::Rect(static_cast<int>(i) * panel_width, 0, panel_width, height), panels[i]);
  }
  return canvas;
}

cv::Scalar SeriesColour(int index) {
  // Tableau-like palette, BGR.
  static const cv::Scalar palette[] = {
      {180, 119, 31},  {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
      {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {34, 189, 188}};
  return palette[index % 8];
}

}  // namespace zdepth
