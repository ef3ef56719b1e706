#include "src/eval/eval_mask.h"

#include <stdexcept>

namespace zdepth {

CropBounds ComputeCrop(EvalCrop crop, int height, int width) {
  if (height <= 0 || width <= 0) {
    throw std::invalid_argument("ComputeCrop: image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be positive");
  }
  const double h = height, w = width;
  // static_cast<int> truncates like numpy's astype(np.int32); the products are >= 0.
  switch (crop) {
    case EvalCrop::kGarg:
      return {static_cast<int>(0.40810811 * h), static_cast<int>(0.99189189 * h),
              static_cast<int>(0.03594771 * w), static_cast<int>(0.96405229 * w)};
    case EvalCrop::kEigen:
      return {static_cast<int>(0.3324324 * h), static_cast<int>(0.91351351 * h),
              static_cast<int>(0.0359477 * w), static_cast<int>(0.96405229 * w)};
    case EvalCrop::kNone:
      break;
  }
  return {0, height, 0, width};
}

std::string CropName(EvalCrop crop) {
  switch (crop) {
    case EvalCrop::kGarg: return "garg";
    case EvalCrop::kEigen: return "eigen";
    case EvalCrop::kNone: break;
  }
  return "none";
}

std::vector<std::uint8_t> DepthEvalMask(const Image& gt_depth, double min_depth, double max_depth, EvalCrop crop) {
  if (gt_depth.channels != 1) throw std::invalid_argument("DepthEvalMask: the GT depth must have 1 channel");
  if (!(min_depth < max_depth)) {
    throw std::invalid_argument("DepthEvalMask: min_depth " + std::to_string(min_depth) + " must be < max_depth " +
                                std::to_string(max_depth));
  }
  const CropBounds b = ComputeCrop(crop, gt_depth.height, gt_depth.width);
  // The script compares its float32 GT with the bounds cast to float32 (numpy keeps the
  // array's dtype against a Python scalar), so a GT of float(1e-3) is not > 1e-3.
  const float lo = static_cast<float>(min_depth), hi = static_cast<float>(max_depth);
  std::vector<std::uint8_t> mask(gt_depth.plane_size(), 0);
  for (int y = b.top; y < b.bottom; ++y) {
    const float* g = gt_depth.row(0, y);
    std::uint8_t* m = mask.data() + static_cast<std::size_t>(y) * gt_depth.width;
    for (int x = b.left; x < b.right; ++x) m[x] = g[x] > lo && g[x] < hi;
  }
  return mask;
}

}  // namespace zdepth
