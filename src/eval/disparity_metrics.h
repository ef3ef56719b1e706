#ifndef ZDEPTH_SRC_EVAL_DISPARITY_METRICS_H_
#define ZDEPTH_SRC_EVAL_DISPARITY_METRICS_H_

// One evaluator for every disparity estimate (ours, OpenCV's, the trainer's), against a
// ground-truth left disparity at the same resolution (src/io/stereo_pair.h: 0 = unknown).
//
// A method's pixel "has a value" when its disparity is finite and > 0 (KITTI's PNG
// convention, src/io/disparity_png.h: 0 = no value). Over the evaluated pixels (GT known,
// and inside the mask if one is given):
//   bad_t   = 100 * #{no value, or |d - gt| > t} / #evaluated          (t = 0.5, 1, 2, 4 px)
//   avgerr  = mean |d - gt|,  rms = sqrt(mean (d - gt)^2),
//   a90     = 90th percentile of |d - gt| (nearest rank: the ceil(0.9 m)-th smallest),
//             these three over the m evaluated pixels that have a value (NaN if m = 0),
//   density = m / #evaluated.
// So a pixel left without a value is an error in bad_t and is reported through density.

#include <cmath>
#include <cstddef>

#include "src/image/image.h"

namespace zdepth {

struct DisparityMetrics {
  double bad05 = 0.0;  // percent
  double bad1 = 0.0;
  double bad2 = 0.0;
  double bad4 = 0.0;
  double avgerr = 0.0;  // pixels
  double rms = 0.0;
  double a90 = 0.0;
  double density = 0.0;  // fraction in [0, 1]
  std::size_t evaluated = 0;  // pixels evaluated
  std::size_t with_value = 0; // of those, pixels where the method gave a value
};

struct DisparityEvaluation {
  DisparityMetrics all;     // every GT-known pixel
  DisparityMetrics nonocc;  // GT-known and visible in the right view (NonOccludedMask)
};

inline bool HasDisparity(float d) { return std::isfinite(d) && d > 0.0f; }

// Non-occluded mask derived from the GT by left-right visibility, 1 = visible, 0 = not
// (or GT unknown). A GT-known left pixel (x, y) with disparity d lands at x - d in the
// right view. It is occluded there when
//   (a) x - d < 0: it falls outside the right image, or
//   (b) some GT-known pixel x' > x of the same row lands strictly further left,
//       x' - d(x') < x - d(x): the ordering of the row is broken, which requires
//       d(x') > d(x) + (x' - x), so x' is the nearer surface and hides x.
// Equal landing positions are not counted as hiding, so integer-quantised GT on a
// slanted surface (neighbouring steps of exactly 1 px) stays visible.
Image NonOccludedMask(const Image& gt);

// mask: nullptr for every GT-known pixel, else pixels with mask > 0.5 only.
// Throws std::invalid_argument if sizes differ or no pixel is evaluated.
DisparityMetrics EvaluateDisparity(const Image& disparity, const Image& gt,
                                   const Image* mask = nullptr);

DisparityEvaluation EvaluateAgainstGt(const Image& disparity, const Image& gt);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_DISPARITY_METRICS_H_
