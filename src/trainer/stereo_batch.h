#ifndef ZDEPTH_SRC_TRAINER_STEREO_BATCH_H_
#define ZDEPTH_SRC_TRAINER_STEREO_BATCH_H_

// One training batch: the left views as the networks' input tensor (N, C, H, W) and every
// pair's StereoPyramid (4 scales, grey views, edge weights) for the loss layers. Set()
// reuses the storage of the previous batch of the same size.

#include <vector>

#include "src/image/image.h"
#include "src/losses/stereo_pyramid.h"
#include "src/nn/tensor.h"

namespace zdepth {

struct StereoBatch {
  nn::Tensor<float> left;               // (N, C, H, W), the DepthNet / ConfidenceNet input
  std::vector<StereoPyramid> pyramids;  // [n]
  // (N, 2, H, W) or empty: each item's left and right hint maps (train --hints,
  // src/losses/hint_loss.h; not the paper's). Set() empties it.
  std::vector<float> hints;

  int size() const { return left.shape.n; }
  int height() const { return left.shape.h; }
  int width() const { return left.shape.w; }

  // lefts[n], rights[n]: one rectified pair each, all of the same size and channel count.
  // Throws std::invalid_argument naming the first mismatch.
  void Set(const std::vector<const Image*>& lefts, const std::vector<const Image*>& rights);
  // After Set: lefts[n], rights[n] (1, H, W) the hints of item n. Throws std::invalid_argument
  // for another count or size.
  void SetHints(const std::vector<Image>& lefts, const std::vector<Image>& rights);
};

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINER_STEREO_BATCH_H_
