#ifndef ZDEPTH_SRC_IO_STEREO_PAIR_H_
#define ZDEPTH_SRC_IO_STEREO_PAIR_H_

// Loading a rectified stereo pair with optional ground-truth disparity.
//
// Ground truth: an 8- or 16-bit single-channel image; disparity in pixels of the
// full-size left view = stored value / gt_scale (Middlebury 8-bit: gt_scale 1, or the
// dataset's factor; KITTI 16-bit: gt_scale 256); 0 = unknown. Convention
// x_right = x_left - d.
//
// Resizing rule (scale != 1): both views are area-resampled to
// round(scale * W) x round(scale * H); the GT is resampled with nearest neighbour (so
// unknown pixels never blend into known ones) and its values multiplied by
// W_new / W_full, because disparities scale with width.
//
// Every failure (missing or unreadable file, colour/size mismatch, GT without a single
// known pixel) throws InputError naming the file, for the CLIs to report and exit 1.

#include <stdexcept>
#include <string>

#include "src/image/image.h"

namespace zdepth {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StereoPairOptions {
  std::string left_path;
  std::string right_path;
  std::string gt_path;   // empty: no ground truth
  double gt_scale = 1.0; // stored GT value per pixel of disparity
  double scale = 1.0;    // image scale in (0, 1]
};

struct StereoPair {
  Image left;   // RGB (or grey), [0, 1]
  Image right;
  Image gt;     // 1 channel, disparity in pixels at the loaded scale, 0 = unknown; empty if none
  int full_width = 0;   // width before resizing
  int full_height = 0;
  double scale = 1.0;
  std::string name;     // stem of the left file's folder or name, for reports

  bool has_gt() const { return !gt.empty(); }
};

// Reads an image file into [0, 1] RGB/grey; throws InputError("<what> '<path>': ...").
Image LoadImageFile(const std::string& path, const std::string& what);

StereoPair LoadStereoPair(const StereoPairOptions& options);

// Number of pixels with a known (> 0) GT disparity.
size_t CountValidGt(const Image& gt);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_STEREO_PAIR_H_
