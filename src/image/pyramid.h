#ifndef ZDEPTH_SRC_IMAGE_PYRAMID_H_
#define ZDEPTH_SRC_IMAGE_PYRAMID_H_

// Area-downsampled pyramid for the paper's four scales (full, 1/2, 1/4, 1/8;
// "Multi-scale Implementation"). Level k+1 has floor(W_k / 2) x floor(H_k / 2) pixels,
// each the area average of the level-k pixels it covers (OpenCV INTER_AREA), so the
// mean intensity is preserved. A disparity in pixels at level k is multiplied by
// W_{k+1} / W_k at level k+1 (disparities scale with width, not with 2^-k, so odd
// widths stay exact).

#include <vector>

#include "src/image/image.h"

namespace zdepth {

constexpr int kPyramidLevels = 4;

// Area resampling to width x height (downsampling averages; upsampling is bilinear).
Image ResizeArea(const Image& image, int width, int height);
// The same into *out, reusing its storage (out must not be image).
void ResizeArea(const Image& image, int width, int height, Image* out);

// levels >= 1; every level must keep at least 2 x 2 pixels.
std::vector<Image> BuildPyramid(const Image& image, int levels = kPyramidLevels);
// The same into *pyramid, reusing the storage of its images (a trainer rebuilding the
// pyramids of every step allocates nothing once sized); image must not be one of them.
void BuildPyramid(const Image& image, int levels, std::vector<Image>* pyramid);

inline double DisparityScale(int from_width, int to_width) {
  return static_cast<double>(to_width) / static_cast<double>(from_width);
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_PYRAMID_H_
