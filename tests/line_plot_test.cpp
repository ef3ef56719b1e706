// The line plot's layout: a legend that wraps into more rows than the default room still
// lies inside the panel (the study's learning-curve figure lost its third row before).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "src/plot/line_plot.h"

namespace zdepth {
namespace {

// The pixels of canvas that are exactly colour (BGR).
int PixelsOfColour(const cv::Mat& canvas, const cv::Scalar& colour) {
  int count = 0;
  for (int y = 0; y < canvas.rows; ++y) {
    for (int x = 0; x < canvas.cols; ++x) {
      const cv::Vec3b p = canvas.at<cv::Vec3b>(y, x);
      if (p[0] == colour[0] && p[1] == colour[1] && p[2] == colour[2]) ++count;
    }
  }
  return count;
}

// Series without data draw only their legend sample, so each series' colour on the canvas
// is its legend entry and nothing else.
PlotPanel PanelWithLegendOnly(int series_count) {
  PlotPanel panel;
  panel.title = "legend";
  panel.x_label = "x";
  panel.y_label = "y";
  for (int i = 0; i < series_count; ++i) {
    PlotSeries s;
    s.label = "a long series label " + std::to_string(i);
    s.colour = SeriesColour(i);
    panel.series.push_back(s);
  }
  return panel;
}

TEST(LinePlotLegend, EveryEntryIsDrawnWhenItWrapsIntoThreeRows) {
  // 640 px wide: about two of these labels fit per row, so six series need three rows.
  const cv::Mat canvas = DrawPanelsSideBySide({PanelWithLegendOnly(6)}, 640, 440);
  for (int i = 0; i < 6; ++i) {
    // A sample is a 26 px line, 4 px thick: its solid core alone is well over 26 pixels.
    EXPECT_GT(PixelsOfColour(canvas, SeriesColour(i)), 26) << "legend entry " << i << " is not on the canvas";
  }
}

TEST(LinePlotLegend, ControlTheCountSeesAMissingEntry) {
  // The check above can fail: a colour that no entry uses is not found.
  const cv::Mat canvas = DrawPanelsSideBySide({PanelWithLegendOnly(6)}, 640, 440);
  EXPECT_EQ(PixelsOfColour(canvas, SeriesColour(7)), 0);
}

}  // namespace
}  // namespace zdepth
