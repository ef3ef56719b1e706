#include "src/training/training_pictures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "src/image/cv_convert.h"
#include "src/plot/line_plot.h"
#include "src/viz/colour_maps.h"

namespace zdepth {

namespace {

PlotSeries Series(const CsvLog& log, const std::string& column, const std::string& label, int colour) {
  PlotSeries s;
  s.label = label;
  s.colour = SeriesColour(colour);
  const std::vector<double> steps = log.Column("step"), values = log.Column(column);
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (std::isfinite(values[i])) {
      s.x.push_back(steps[i]);
      s.y.push_back(values[i]);
    }
  return s;
}

cv::Mat GreyPlane(const float* plane, int width, int height) {
  cv::Mat grey(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float v = plane[static_cast<std::size_t>(y) * width + x];
      grey.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(255.0 * std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f)));
    }
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace

void WriteLossCurves(const std::string& path, const CsvLog& log, const CsvLog* val) {
  PlotPanel terms{"loss terms (training)", "step", "loss", {}, {}};
  const char* names[] = {"pm", "vr", "ds", "dc", "conf"};
  const char* labels[] = {"L_PM", "L_VR", "L_DS", "L_DC", "L_conf"};
  for (int k = 0; k < 5; ++k) terms.series.push_back(Series(log, names[k], labels[k], k));
  const std::vector<double> ssim = log.Column("ssim");
  if (std::any_of(ssim.begin(), ssim.end(), [](double v) { return v != 0.0 && std::isfinite(v); }))
    terms.series.push_back(Series(log, "ssim", "L_SSIM", 5));  // --loss ssim_l1
  PlotPanel total{"L_total (Eq. 2)", "step", "loss", {Series(log, "total", "training", 0)}, {}};
  if (val != nullptr && !val->rows().empty()) total.series.push_back(Series(*val, "total", "validation", 1));
  const cv::Mat canvas = DrawPanelsSideBySide({terms, total}, 640, 460);
  if (!cv::imwrite(path, canvas)) throw std::runtime_error("cannot write '" + path + "'");
}

cv::Mat SampleRow(const Image& input, const float* disparity_fraction, const float* lpm, const float* confidence,
                  double max_fraction) {
  const int w = input.width, h = input.height;
  Image disparity(w, h, 1);
  std::copy(disparity_fraction, disparity_fraction + input.plane_size(), disparity.data.begin());
  std::vector<cv::Mat> tiles = {ToMat8U(input), ColourDisparity(disparity, max_fraction)};
  tiles.push_back(GreyPlane(lpm, w, h));
  tiles.push_back(confidence != nullptr ? GreyPlane(confidence, w, h) : cv::Mat(h, w, CV_8UC3, cv::Scalar(64, 64, 64)));
  for (cv::Mat& t : tiles)
    if (t.channels() == 1) cv::cvtColor(t, t, cv::COLOR_GRAY2BGR);
  cv::Mat row;
  cv::hconcat(tiles, row);
  return row;
}

}  // namespace zdepth
