#ifndef ZDEPTH_SRC_OPTIMIZE_DISPARITY_FIELDS_H_
#define ZDEPTH_SRC_OPTIMIZE_DISPARITY_FIELDS_H_

// The unknowns of the per-image optimisation: the dense left disparity d_l and the right
// disparity d_r of one pyramid level, in pixels of that level (x_r = x_l - d_l,
// x_l = x_r + d_r). One double per pixel, so each is a Ceres parameter block of size 1.

#include <cstddef>
#include <vector>

#include "src/image/image.h"
#include "src/image/stereo_view.h"

namespace zdepth {

struct DisparityFields {
  int width = 0;
  int height = 0;
  std::vector<double> left, right;  // row-major, width * height each

  DisparityFields() = default;
  DisparityFields(int w, int h, double fill = 0.0)
      : width(w), height(h), left(static_cast<std::size_t>(w) * h, fill), right(left) {}

  std::vector<double>& of(View v) { return v == View::kLeft ? left : right; }
  const std::vector<double>& of(View v) const { return v == View::kLeft ? left : right; }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
};

// Bilinear resampling of both fields to width x height (cv::resize, pixel centres
// aligned), values multiplied by the width ratio (disparities scale with width).
DisparityFields UpsampleFields(const DisparityFields& coarse, int width, int height);

Image FieldToImage(const std::vector<double>& field, int width, int height);

// The right view's disparity implied by a left one (px): every left pixel x is carried to
// x_r = round(x - d_l(x)) of its row, the largest disparity winning where several land
// (the nearer surface hides the farther). A right pixel nothing lands on (a disocclusion,
// or the strip no left pixel reaches) takes the smaller of its row's nearest landed values
// to the left and to the right: what is uncovered there is the background. A row nothing
// lands on is 0. For initialising the optimiser from a left-only estimate (a net's
// prediction, a GT).
std::vector<double> RightFromLeft(const std::vector<double>& left, int width, int height);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_DISPARITY_FIELDS_H_
