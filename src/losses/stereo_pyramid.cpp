#include "src/losses/stereo_pyramid.h"

#include <stdexcept>
#include <string>

namespace zdepth {

void BuildStereoPyramid(const Image& left, const Image& right, StereoPyramid* pyramid) {
  if (left.empty() || right.empty()) throw std::invalid_argument("BuildStereoPyramid: empty image");
  if (left.width != right.width || left.height != right.height || left.channels != right.channels) {
    throw std::invalid_argument(
        "BuildStereoPyramid: left is " + std::to_string(left.width) + "x" + std::to_string(left.height) +
        "x" + std::to_string(left.channels) + ", right is " + std::to_string(right.width) + "x" +
        std::to_string(right.height) + "x" + std::to_string(right.channels));
  }
  BuildPyramid(left, kPyramidLevels, &pyramid->left);
  BuildPyramid(right, kPyramidLevels, &pyramid->right);
  for (auto* v : {&pyramid->left_grey, &pyramid->right_grey}) v->resize(kPyramidLevels);
  for (auto* v : {&pyramid->left_edges, &pyramid->right_edges}) v->resize(kPyramidLevels);
  for (int s = 0; s < kPyramidLevels; ++s) {
    ToGrey(pyramid->left[s], &pyramid->left_grey[s]);
    ToGrey(pyramid->right[s], &pyramid->right_grey[s]);
    ComputeEdgeWeightMaps(pyramid->left[s], &pyramid->left_edges[s]);
    ComputeEdgeWeightMaps(pyramid->right[s], &pyramid->right_edges[s]);
  }
}

StereoPyramid BuildStereoPyramid(const Image& left, const Image& right) {
  StereoPyramid pyramid;
  BuildStereoPyramid(left, right, &pyramid);
  return pyramid;
}

}  // namespace zdepth
