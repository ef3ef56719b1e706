#ifndef ZDEPTH_SRC_EVAL_DEPTH_METRICS_H_
#define ZDEPTH_SRC_EVAL_DEPTH_METRICS_H_

// The depth error measures of Eigen et al. (NIPS 2014) as monodepth's published evaluation
// (utils/evaluation_utils.py, compute_errors) computes them, over the m evaluated pixels of
// one image with ground truth g > 0 and prediction p > 0 (both in metres):
//   abs_rel = mean |g - p| / g          sq_rel  = mean (g - p)^2 / g
//   rms     = sqrt(mean (g - p)^2)      log_rms = sqrt(mean (ln g - ln p)^2)
//   a_k     = #{max(g / p, p / g) < 1.25^k} / m,  k = 1, 2, 3   (strict <)
// A data set's figure is the plain mean of the per-image figures (every image weighs the
// same, whatever its pixel count), as the script's `abs_rel.mean()` does.
//
// The script clips the prediction to [min_depth, max_depth] before these measures
// (ClipDepth); the ground truth is never clipped, only masked (src/eval/eval_mask.h).
// Arithmetic is double; the script mixes float32 and float64, so its figures can differ
// from ours in the 7th significant digit.

#include <cstddef>
#include <vector>

namespace zdepth {

struct DepthErrors {
  double abs_rel = 0.0;
  double sq_rel = 0.0;
  double rms = 0.0;
  double log_rms = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;
  double a3 = 0.0;
};

// gt and pred: the evaluated pixels, same length, every value finite and > 0.
// Throws std::invalid_argument if the lengths differ, no pixel is given, or a value is
// not finite and > 0 (an empty mask or an unclipped prediction is the caller's bug).
DepthErrors ComputeDepthErrors(const std::vector<double>& gt, const std::vector<double>& pred);

// Mean of each figure over images; throws std::invalid_argument if per_image is empty.
DepthErrors MeanDepthErrors(const std::vector<DepthErrors>& per_image);

// The script's clipping: p < min -> min, p > max -> max (so +inf -> max). NaN is not
// clipped (the callers reject NaN predictions before).
double ClipDepth(double depth, double min_depth, double max_depth);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_DEPTH_METRICS_H_
