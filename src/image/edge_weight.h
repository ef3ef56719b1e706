#ifndef ZDEPTH_SRC_IMAGE_EDGE_WEIGHT_H_
#define ZDEPTH_SRC_IMAGE_EDGE_WEIGHT_H_

// Edge-aware weight of the disparity smoothness loss (Eq. 6): exp(-|dI|) for the
// forward difference between (x, y) and its neighbour (x + 1, y) or (x, y + 1).
// For a colour image |dI| is the mean over channels of the absolute difference
// (Godard et al.'s convention); intensities are in [0, 1], so the weight is in [e^-1, 1].

#include <cmath>

#include "src/image/image.h"

namespace zdepth {

enum class Axis { kX, kY };

inline double EdgeWeight(const Image& image, int x, int y, Axis axis) {
  const int x2 = axis == Axis::kX ? x + 1 : x;
  const int y2 = axis == Axis::kY ? y + 1 : y;
  double grad = 0.0;
  for (int c = 0; c < image.channels; ++c) grad += std::abs(image.at(c, y2, x2) - image.at(c, y, x));
  return std::exp(-grad / image.channels);
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_EDGE_WEIGHT_H_
