#ifndef ZDEPTH_SRC_INFERENCE_PATCH_MATCHING_CONFIDENCE_H_
#define ZDEPTH_SRC_INFERENCE_PATCH_MATCHING_CONFIDENCE_H_

// The quantity ConfidenceNet learns (paper, Eq. 8-9), computed from a stereo pair instead
// of predicted from the left image alone:
//
//   c(x, y) = 1 - l(x, y),   l = the per-pixel patch matching loss of Eq. 3-4
//
// of the left view at full network resolution, with the predicted left disparity, the
// first (full-scale) patch size and the ZNCC regularisation of the training run. It is the
// training target itself (the trainer's lpm_left, src/losses/stereo_loss.h), so it is the
// stereo reference point of the study's confidence comparison: what a monocular
// ConfidenceNet could at best reproduce.

#include "src/image/image.h"

namespace zdepth {

// left, right: (C, H, W) colour in [0, 1], the network's input size (resized as the
// network input is); disparity: (1, H, W) left disparity, fraction of the width. Returns
// (1, H, W) in [0, 1). Throws std::invalid_argument on mismatched sizes, an even or
// non-positive patch size, or a non-finite disparity.
Image PatchMatchingConfidence(const Image& left, const Image& right, const Image& disparity, int patch_size,
                              double zncc_epsilon);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_INFERENCE_PATCH_MATCHING_CONFIDENCE_H_
