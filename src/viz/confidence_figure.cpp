#include "src/viz/confidence_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "src/data/stereo_dataset.h"
#include "src/image/bilinear_resize.h"
#include "src/image/cv_convert.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/calib_file.h"
#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/npy.h"
#include "src/viz/colour_maps.h"

namespace zdepth {
namespace {

constexpr double kTextScale = 0.4;
const cv::Scalar kTextColour(0, 0, 0);
const cv::Scalar kBackground(255, 255, 255);

struct RunFiles {
  kitti::NpyFloatStack disparities, confidences, pm_confidences;  // the last two only for run A
};

kitti::NpyFloatStack ReadStack(const std::string& dir, const std::string& name, int list_size,
                               const std::string& list_name) {
  const std::string path = (std::filesystem::path(dir) / name).string();
  if (!std::filesystem::is_regular_file(path)) throw InputError("'" + path + "' does not exist");
  kitti::NpyFloatStack s = kitti::ReadNpyFloatStack(path);
  if (s.count != list_size)
    throw InputError("'" + path + "' holds " + std::to_string(s.count) + " images, the list '" + list_name +
                     "' has " + std::to_string(list_size));
  return s;
}

void RequireSameShape(const kitti::NpyFloatStack& a, const kitti::NpyFloatStack& b, const std::string& dir,
                      const std::string& name) {
  if (a.height != b.height || a.width != b.width)
    throw InputError("'" + dir + "/" + name + "' is " + std::to_string(b.width) + "x" + std::to_string(b.height) +
                     ", disparities.npy of the same run is " + std::to_string(a.width) + "x" + std::to_string(a.height));
}

void Validate(const ConfidenceFigureOptions& o) {
  if (o.data_path.empty() || o.filenames_file.empty()) throw InputError("--data_path and --filenames_file are required");
  if (o.run_a.empty() || o.run_b.empty()) throw InputError("--run_a and --run_b are required");
  if (o.tile_width < 16) throw InputError("--tile_width must be >= 16, got " + std::to_string(o.tile_width));
  if (!(o.overlay_alpha >= 0.0 && o.overlay_alpha <= 1.0))
    throw InputError("--overlay_alpha must be in [0, 1], got " + std::to_string(o.overlay_alpha));
}

std::vector<int> CheckedFrames(const ConfidenceFigureOptions& o, const StereoDataset& list) {
  if (o.frames.empty()) {
    if (o.frame_count < 1) throw InputError("--num_frames must be >= 1, got " + std::to_string(o.frame_count));
    return DefaultFigureFrames(list.size(), o.frame_count);
  }
  for (int f : o.frames)
    if (f < 0 || f >= list.size())
      throw InputError("--frames: index " + std::to_string(f) + " is out of range: the list '" + list.list_name() +
                       "' has " + std::to_string(list.size()) + " entries (0.." + std::to_string(list.size() - 1) + ")");
  return o.frames;
}

void PutText(cv::Mat& canvas, const std::string& text, cv::Point origin, const cv::Scalar& colour = kTextColour) {
  cv::putText(canvas, text, origin, cv::FONT_HERSHEY_SIMPLEX, kTextScale, colour, 1, cv::LINE_AA);
}

cv::Mat ToBgr(const cv::Mat& m) {
  if (m.channels() == 3) return m;
  cv::Mat bgr;
  cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// f B of a frame from its date's calib_cam_to_cam.txt (Eigen-split convention).
double FocalTimesBaseline(const std::string& data_path, const kitti::KittiRawFrame& frame) {
  const std::string calib =
      kitti::ResolveDataPath(data_path, kitti::CalibrationDir(frame) + "/" + kitti::kCamToCamFileName);
  if (!std::filesystem::is_regular_file(calib)) throw InputError("calibration '" + calib + "' does not exist");
  const kitti::FocalBaseline fb = kitti::FocalLengthBaseline(kitti::CalibrationFile::Read(calib), frame.camera);
  return fb.focal * fb.baseline;
}

// Dense GT depth as disparity in px of the original image: d = f B / z (0 = no GT).
Image GroundTruthDisparity(const std::string& data_path, const kitti::KittiRawFrame& frame, double fb,
                           const Image& input) {
  const std::string path = kitti::ResolveDataPath(data_path, kitti::GroundTruthDepthPath(frame, frame.camera));
  if (!std::filesystem::is_regular_file(path)) throw InputError("GT depth '" + path + "' does not exist");
  Image d = kitti::ReadKittiDepthPng(path);
  if (d.width != input.width || d.height != input.height)
    throw InputError("GT depth '" + path + "' is " + std::to_string(d.width) + "x" + std::to_string(d.height) +
                     ", its image is " + std::to_string(input.width) + "x" + std::to_string(input.height));
  for (float& v : d.data) v = v > 0.0f ? static_cast<float>(fb / v) : 0.0f;
  return d;
}

// A network map of image n resized bilinearly to the tile, times scale.
Image TileMap(const kitti::NpyFloatStack& s, int n, int w, int h, double scale) {
  Image m = ResizeBilinear(s.Slice(n), w, h);
  for (float& v : m.data) v = static_cast<float>(v * scale);
  return m;
}

float MaxFinite(const Image& m) {
  float best = 0.0f;
  for (float v : m.data)
    if (std::isfinite(v)) best = std::max(best, v);
  return best;
}

cv::Mat DrawHeader(const ConfidenceFigureOptions& o, int tile_width) {
  cv::Mat header(kFigureHeaderHeight, kFigureColumns * tile_width, CV_8UC3, kBackground);
  const std::string titles[kFigureColumns] = {"input",
                                              "GT depth (as disparity)",
                                              "depth A: " + o.label_a,
                                              "depth B: " + o.label_b,
                                              "ZNCC loss L_PM (A)",
                                              "est. confidence (A)",
                                              "overlay (A)"};
  for (int c = 0; c < kFigureColumns; ++c) {
    cv::Mat cell = header(cv::Rect(c * tile_width, 0, tile_width, kFigureHeaderHeight));
    PutText(cell, titles[c], {3, kFigureHeaderHeight - 5});
  }
  return header;
}

// A colour bar of the map over [0, 1], left to right.
void DrawBar(cv::Mat& canvas, cv::Rect where, bool turbo) {
  Image ramp(where.width, 1, 1);
  for (int x = 0; x < where.width; ++x) ramp.at(0, 0, x) = static_cast<float>((x + 0.5) / where.width);
  cv::Mat bar = turbo ? ColourDisparity(ramp, 1.0) : ColourRedYellow(ramp);
  cv::resize(bar, canvas(where), where.size(), 0, 0, cv::INTER_NEAREST);
  cv::rectangle(canvas, where, kTextColour, 1);
}

cv::Mat DrawLegend(const ConfidenceFigureOptions& o, int width) {
  cv::Mat legend(kFigureLegendHeight, width, CV_8UC3, kBackground);
  const int bar = std::min(160, width / 4);
  DrawBar(legend, {4, 4, bar, 12}, true);
  PutText(legend,
          "depth columns: disparity f*B/depth in px at the original width, 0 (blue, far) .. the row's max "
          "(red, near; printed on the GT tile); black = no value",
          {bar + 10, 15});
  DrawBar(legend, {4, 23, bar, 12}, false);
  char overlay[64];
  std::snprintf(overlay, sizeof(overlay), "%.2f", o.overlay_alpha);
  PutText(legend,
          "L_PM = 1 - pm_confidence, confidence: 0 (red) .. 1 (yellow); overlay = (1 - a) input + a confidence, a = " +
              std::string(overlay),
          {bar + 10, 34});
  return legend;
}

}  // namespace

std::vector<int> DefaultFigureFrames(int n, int count) {
  if (n < 1 || count < 1) throw std::invalid_argument("DefaultFigureFrames: need n >= 1 and count >= 1");
  std::vector<int> frames;
  const int k = std::min(n, count);
  for (int i = 0; i < k; ++i) frames.push_back(static_cast<int>(static_cast<long long>(i) * n / k));
  return frames;
}

ConfidenceFigure DrawConfidenceFigure(const ConfidenceFigureOptions& o) {
  Validate(o);
  const StereoDataset list = StereoDataset::Open(o.data_path, o.filenames_file);
  const std::vector<int> frames = CheckedFrames(o, list);
  RunFiles a, b;
  a.disparities = ReadStack(o.run_a, "disparities.npy", list.size(), o.filenames_file);
  a.confidences = ReadStack(o.run_a, "confidences.npy", list.size(), o.filenames_file);
  a.pm_confidences = ReadStack(o.run_a, "pm_confidences.npy", list.size(), o.filenames_file);
  RequireSameShape(a.disparities, a.confidences, o.run_a, "confidences.npy");
  RequireSameShape(a.disparities, a.pm_confidences, o.run_a, "pm_confidences.npy");
  b.disparities = ReadStack(o.run_b, "disparities.npy", list.size(), o.filenames_file);

  ConfidenceFigure fig;
  fig.tile_width = o.tile_width;
  std::vector<cv::Mat> rows;
  for (int n : frames) {
    const std::string& relative = list.entry(n).left;
    const Image input = LoadImageFile(list.LeftPath(n), "image");
    if (fig.tile_height == 0)
      fig.tile_height = std::max(1, static_cast<int>(std::lround(static_cast<double>(o.tile_width) * input.height / input.width)));
    const int w = fig.tile_width, h = fig.tile_height;
    kitti::KittiRawFrame frame;
    try {
      frame = kitti::ParseKittiRawPath(relative);
    } catch (const std::invalid_argument& e) {
      throw InputError("list '" + o.filenames_file + "' entry " + std::to_string(n) + ": " + e.what());
    }
    const double fb = FocalTimesBaseline(o.data_path, frame);
    const Image gt = GroundTruthDisparity(o.data_path, frame, fb, input);
    // disparities.npy holds fractions of the width: x W_orig gives px at the original width.
    const Image disp_a = TileMap(a.disparities, n, w, h, input.width);
    const Image disp_b = TileMap(b.disparities, n, w, h, input.width);
    Image lpm = TileMap(a.pm_confidences, n, w, h, 1.0);
    for (float& v : lpm.data) v = 1.0f - v;  // L_PM = 1 - pm_confidence (the paper's Eq. 3 in [0, 1])
    const Image confidence = TileMap(a.confidences, n, w, h, 1.0);

    double max_disparity = std::max({MaxFinite(gt), MaxFinite(disp_a), MaxFinite(disp_b)});
    if (!(max_disparity > 0.0)) max_disparity = 1.0;  // nothing to show: any range draws black
    fig.rows.push_back({n, relative, max_disparity});

    std::vector<cv::Mat> tiles(kFigureColumns);
    cv::resize(ToBgr(ToMat8U(input)), tiles[0], {w, h}, 0, 0, cv::INTER_AREA);
    cv::resize(ColourDisparity(gt, max_disparity), tiles[1], {w, h}, 0, 0, cv::INTER_NEAREST);
    tiles[2] = ColourDisparity(disp_a, max_disparity);
    tiles[3] = ColourDisparity(disp_b, max_disparity);
    tiles[4] = ColourRedYellow(lpm);
    tiles[5] = ColourRedYellow(confidence);
    cv::addWeighted(tiles[0], 1.0 - o.overlay_alpha, tiles[5], o.overlay_alpha, 0.0, tiles[6]);
    char range[48];
    std::snprintf(range, sizeof(range), "0-%.1f px", max_disparity);
    PutText(tiles[1], range, {3, 12}, cv::Scalar(255, 255, 255));
    cv::Mat row;
    cv::hconcat(tiles, row);
    rows.push_back(row);
  }
  rows.insert(rows.begin(), DrawHeader(o, fig.tile_width));
  rows.push_back(DrawLegend(o, kFigureColumns * fig.tile_width));
  cv::vconcat(rows, fig.picture);
  return fig;
}

}  // namespace zdepth
