#ifndef ZDEPTH_SRC_VIZ_CONFIDENCE_FIGURE_H_
#define ZDEPTH_SRC_VIZ_CONFIDENCE_FIGURE_H_

// The study's version of the paper's confidence figure (Fig. "Confidence estimation
// results": input, estimated depth, ZNCC loss, estimated confidence, overlay), with ground
// truth and a second run added. One row per test frame; the columns (kFigureColumns):
//   0 input image                      area-resized to the tile
//   1 GT depth (dense), as disparity   f B / z in px at the original width, black = no GT
//   2 run A's disparity                d x W_orig (d = fraction of the width, disparities.npy)
//   3 run B's disparity                the same for run B
//   4 run A's ZNCC loss L_PM           1 - pm_confidences.npy (Eq. 3 normalised to [0, 1])
//   5 run A's ConfidenceNet output     confidences.npy
//   6 overlay                          (1 - alpha) input + alpha column 5, per channel
// Depth is drawn as disparity (inverse depth, turbo, ColourDisparity) because it spreads
// near and far structure evenly; columns 1-3 share one range per row, 0 .. the row's largest
// value, printed on the GT tile, so the three are comparable. Columns 4-6 use the paper's
// red (0) to yellow (1) bar (RedYellow). A header row names the columns, a legend row under
// the tiles explains both colour maps.
//
// Network outputs (at the network's size, e.g. 256x128) are resized bilinearly to the tile
// (they were predicted from the whole image resized to the network size, so stretching them
// back restores the image's aspect); the GT with nearest neighbour, so holes stay holes.
// Tiles are tile_width wide and keep the first frame's aspect (H_orig / W_orig).
//
// Inputs: run_a/{disparities,confidences,pm_confidences}.npy and run_b/disparities.npy,
// (N, H, W) float32 with N = the list's length (prediction i belongs to line i); the frame's
// calibration <data_path>/<date>/calib_cam_to_cam.txt (f, B as the Eigen-split evaluation,
// src/kitti/focal_baseline.h) and its GT <date>/<drive>/proj_depth/groundtruth/image_02/<frame>.png.
// Every missing or inconsistent input throws InputError naming it.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace zdepth {

constexpr int kFigureColumns = 7;
constexpr int kFigureHeaderHeight = 18;  // px, the column titles
constexpr int kFigureLegendHeight = 40;  // px, the colour bars under the tiles

struct ConfidenceFigureOptions {
  std::string data_path;
  std::string filenames_file;
  std::string run_a, run_b;  // predict output folders
  std::string label_a = "zncc", label_b = "ssim_l1";
  std::vector<int> frames;   // indices into the list; empty: DefaultFigureFrames(N, frame_count)
  int frame_count = 4;
  int tile_width = 310;
  double overlay_alpha = 0.5;
};

struct ConfidenceFigureRow {
  int frame = 0;               // index into the list
  std::string left;            // its left image, relative to data_path
  double max_disparity = 0.0;  // px at the original width: the row's range of columns 1-3
};

struct ConfidenceFigure {
  cv::Mat picture;  // 8-bit BGR: header, rows x kFigureColumns tiles, legend
  int tile_width = 0, tile_height = 0;
  std::vector<ConfidenceFigureRow> rows;

  // Where tile (row, column) sits in picture.
  cv::Rect Tile(int row, int column) const {
    return {column * tile_width, kFigureHeaderHeight + row * tile_height, tile_width, tile_height};
  }
};

// count indices spread evenly over a list of n: i n / count (n = 200, count = 4: 0, 50,
// 100, 150); every index when n <= count. Throws std::invalid_argument for n < 1 or count < 1.
std::vector<int> DefaultFigureFrames(int n, int count);

ConfidenceFigure DrawConfidenceFigure(const ConfidenceFigureOptions& options);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_VIZ_CONFIDENCE_FIGURE_H_
