#ifndef ZDEPTH_SRC_EVAL_KITTI_EVALUATION_H_
#define ZDEPTH_SRC_EVAL_KITTI_EVALUATION_H_

// One test image's figures under monodepth's evaluation protocol (evaluate_kitti.py),
// from a predicted disparity (as a fraction of the image width, any size, the network's
// output) and optionally a predicted confidence, against the GT of src/eval/kitti_test_set.h.
//
//  1. The prediction is resized bilinearly to the GT's W x H (cv2.resize INTER_LINEAR,
//     src/image/bilinear_resize.h) and multiplied by W: disparity d in pixels.
//  2. Depth p = f B / d. A zero disparity gives an infinite depth, which the splits treat
//     differently, as the script does: eigen and dense set it to 0 (so it is then clipped to
//     min_depth); kitti keeps +inf (clipped to max_depth). Negative d gives p < 0 -> min_depth.
//  3. p is clipped to [min_depth, max_depth]; the GT is not.
//  4. Mask: eigen and dense: g in (min_depth, max_depth) and inside the crop
//     (src/eval/eval_mask.h); kitti: GT disparity > 0 only (the script applies neither the
//     depth range nor a crop on this split, so --garg_crop / --eigen_crop do nothing there).
//  5. abs_rel .. a3 over the mask (src/eval/depth_metrics.h).
//  6. D1-all (src/eval/d1_error.h) of d against the GT disparity over the same mask: kitti
//     (its PNG / 256) and dense (f B / g); eigen has none (the script prints 0 for it).
//  7. With a confidence (resized bilinearly like the disparity, not scaled): sparsification
//     of abs_rel, rmse and a1 over the mask's pixels with the clipped p (Poggi et al.,
//     src/eval/sparsification.h), and where D1 exists the D1 confidence AUC
//     (src/eval/d1_confidence_auc.h).
// Errors name the test image: an empty mask, a NaN or infinite prediction or confidence.

#include <cstddef>
#include <string>
#include <vector>

#include "src/eval/d1_confidence_auc.h"
#include "src/eval/d1_error.h"
#include "src/eval/depth_metrics.h"
#include "src/eval/eval_mask.h"
#include "src/eval/kitti_test_set.h"
#include "src/eval/sparsification.h"
#include "src/image/image.h"
#include "src/kitti/npy.h"

namespace zdepth {

struct EvaluationOptions {
  EvalSplit split = EvalSplit::kEigen;
  double min_depth = 1e-3;
  double max_depth = 80.0;
  EvalCrop crop = EvalCrop::kNone;
  D1Rule d1_rule = D1Rule::kMonodepth;
  int steps = kSparsificationSteps;
  unsigned long long seed = 1;  // the random order of image i uses seed + i
};

struct ImageEvaluation {
  std::size_t pixels = 0;  // in the mask
  DepthErrors errors;
  bool has_d1 = false;
  double d1_all = 0.0;     // percent
  bool has_confidence = false;
  SparsificationResult sparsification;
  D1ConfidenceAuc d1_auc;  // has_confidence && has_d1
};

// Throws InputError "<what> '<path>': image <n> has value nan at (x .., y ..)" for the first
// value of the stack that is not finite (the program checks its inputs before any work).
void CheckStackFinite(const kitti::NpyFloatStack& stack, const std::string& what, const std::string& path);

// Step 1: a prediction (width fractions, any size) as px at the GT's width x height.
Image DisparityInPixels(const Image& prediction, int width, int height);

// The prediction's depth after steps 1-3, for the whole image (tests, pictures).
Image PredictedDepth(EvalSplit split, const Image& disparity_px, double focal_baseline, double min_depth,
                     double max_depth);

// index: the image's position (for the random order's seed); name: for messages.
// prediction and confidence: 1-channel, any size, finite (checked). confidence may be null.
ImageEvaluation EvaluateTestImage(const TestGroundTruth& gt, const Image& prediction, const Image* confidence,
                                  const EvaluationOptions& options, std::size_t index, const std::string& name);

struct EvaluationSummary {
  std::size_t images = 0;
  DepthErrors errors;      // means over images
  bool has_d1 = false;
  double d1_all = 0.0;
  bool has_confidence = false;
  SparsificationResult sparsification;  // mean curves and figures
  double d1_auc = 0.0, d1_optimal_auc = 0.0;  // means over images (has_d1 && has_confidence)
  std::vector<double> d1_roc, d1_optimal_roc;  // mean ROCs at densities k / S
};

// Throws std::invalid_argument if per_image is empty.
EvaluationSummary SummariseEvaluations(const std::vector<ImageEvaluation>& per_image);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_KITTI_EVALUATION_H_
