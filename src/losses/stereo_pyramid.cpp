#include "src/losses/stereo_pyramid.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace zdepth {

StereoPyramid BuildStereoPyramid(const Image& left, const Image& right) {
  if (left.empty() || right.empty()) throw std::invalid_argument("BuildStereoPyramid: empty image");
  if (left.width != right.width || left.height != right.height || left.channels != right.channels) {
    throw std::invalid_argument(
        "BuildStereoPyramid: left is " + std::to_string(left.width) + "x" + std::to_string(left.height) +
        "x" + std::to_string(left.channels) + ", right is " + std::to_string(right.width) + "x" +
        std::to_string(right.height) + "x" + std::to_string(right.channels));
  }
  const std::vector<Image> lefts = BuildPyramid(left, kPyramidLevels);
  const std::vector<Image> rights = BuildPyramid(right, kPyramidLevels);
  StereoPyramid pyramid;
  for (int s = 0; s < kPyramidLevels; ++s) {
    StereoScale& scale = pyramid.scales[s];
    scale.left = lefts[s];
    scale.right = rights[s];
    scale.left_grey = ToGrey(scale.left);
    scale.right_grey = ToGrey(scale.right);
    scale.left_edges = ComputeEdgeWeightMaps(scale.left);
    scale.right_edges = ComputeEdgeWeightMaps(scale.right);
  }
  return pyramid;
}

}  // namespace zdepth
