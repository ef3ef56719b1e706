#include "src/inference/patch_matching_confidence.h"

#include <stdexcept>
#include <string>

#include "src/losses/patch_matching_loss.h"

namespace zdepth {

Image PatchMatchingConfidence(const Image& left, const Image& right, const Image& disparity, int patch_size,
                              double zncc_epsilon) {
  if (left.width != right.width || left.height != right.height || left.channels != right.channels)
    throw std::invalid_argument("PatchMatchingConfidence: left and right images differ in size");
  if (disparity.width != left.width || disparity.height != left.height || disparity.channels != 1)
    throw std::invalid_argument("PatchMatchingConfidence: disparity is " + std::to_string(disparity.width) + "x" +
                                std::to_string(disparity.height) + ", the images " + std::to_string(left.width) +
                                "x" + std::to_string(left.height));
  const Image left_grey = ToGrey(left), right_grey = ToGrey(right);
  Image confidence(left.width, left.height, 1);
  // Disparity values are width fractions: pixels_per_unit = W, as in training (Eq. 3).
  PatchMatchingForward<float>(left_grey, right_grey, View::kLeft, patch_size, zncc_epsilon, disparity.data.data(),
                              static_cast<double>(left.width), confidence.data.data(), nullptr);
  for (float& v : confidence.data) v = 1.0f - v;
  return confidence;
}

}  // namespace zdepth
