#ifndef ZDEPTH_SRC_EVAL_EVAL_MASK_H_
#define ZDEPTH_SRC_EVAL_EVAL_MASK_H_

// Which ground-truth pixels a depth evaluation counts, as monodepth's evaluate_kitti.py
// decides for the Eigen split (and we for the dense split):
//   mask = (g > min_depth) && (g < max_depth)            open interval, strict on both ends
//          && (y, x) inside the crop, if one is chosen,
// compared in float (the GT's type) with the bounds rounded to float, as numpy does.
// The crops are fractions of the GT image's height H and width W, truncated to integers
// (numpy's astype(np.int32) of the positive products, i.e. floor), giving rows
// [top, bottom) and columns [left, right) (numpy slicing, end excluded):
//   Garg et al. ECCV 2016:   top 0.40810811 H, bottom 0.99189189 H, left 0.03594771 W, right 0.96405229 W
//   Eigen et al. NIPS 2014:  top 0.3324324 H,  bottom 0.91351351 H, left 0.0359477 W,  right 0.96405229 W
//                            (the script found these "by trial and error" to reproduce Eigen's numbers)
// e.g. Garg on 375 x 1242: rows [153, 371), columns [44, 1197); on 370 x 1224 the left bound
// is 0.03594771 * 1224 = 43.99999704 -> 43, not 44.

#include <cstdint>
#include <string>
#include <vector>

#include "src/image/image.h"

namespace zdepth {

enum class EvalCrop { kNone, kGarg, kEigen };

struct CropBounds {
  int top = 0;     // first row inside
  int bottom = 0;  // one past the last row inside
  int left = 0;    // first column inside
  int right = 0;   // one past the last column inside
};

// The whole image for kNone. Throws std::invalid_argument for a non-positive size.
CropBounds ComputeCrop(EvalCrop crop, int height, int width);

// "none", "garg", "eigen".
std::string CropName(EvalCrop crop);

// 1 = evaluated, 0 = not, row-major H x W, from a 1-channel GT depth (0 = no GT). NaN GT
// is never inside. Throws std::invalid_argument if gt is not 1-channel or min >= max.
std::vector<std::uint8_t> DepthEvalMask(const Image& gt_depth, double min_depth, double max_depth, EvalCrop crop);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_EVAL_MASK_H_
