#include "src/trainer/stereo_batch.h"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

namespace zdepth {

void StereoBatch::Set(const std::vector<const Image*>& lefts, const std::vector<const Image*>& rights) {
  if (lefts.empty() || lefts.size() != rights.size())
    throw std::invalid_argument("StereoBatch: need as many right views as left views (>= 1), got " +
                                std::to_string(lefts.size()) + " and " + std::to_string(rights.size()));
  const Image& first = *lefts[0];
  const int n = static_cast<int>(lefts.size());
  for (int b = 0; b < n; ++b)
    for (const Image* view : {lefts[b], rights[b]})
      if (view->width != first.width || view->height != first.height || view->channels != first.channels)
        throw std::invalid_argument("StereoBatch: item " + std::to_string(b) + " is " + std::to_string(view->width) +
                                    "x" + std::to_string(view->height) + "x" + std::to_string(view->channels) +
                                    ", item 0 is " + std::to_string(first.width) + "x" +
                                    std::to_string(first.height) + "x" + std::to_string(first.channels));
  hints.clear();
  left.Reshape({n, first.channels, first.height, first.width});
  pyramids.resize(n);
  // One item per thread (the pyramid code runs serially inside a parallel region).
#pragma omp parallel for schedule(static)
  for (int b = 0; b < n; ++b) {
    // Image is planar (C, H, W), exactly one NCHW batch item.
    std::memcpy(left.data() + b * left.shape.image(), lefts[b]->data.data(), left.shape.image() * sizeof(float));
    BuildStereoPyramid(*lefts[b], *rights[b], &pyramids[b]);
  }
}

void StereoBatch::SetHints(const std::vector<Image>& lefts, const std::vector<Image>& rights) {
  const int n = size();
  if (static_cast<int>(lefts.size()) != n || static_cast<int>(rights.size()) != n)
    throw std::invalid_argument("StereoBatch: " + std::to_string(lefts.size()) + " left and " +
                                std::to_string(rights.size()) + " right hints for " + std::to_string(n) + " items");
  const std::size_t plane = static_cast<std::size_t>(width()) * height();
  hints.resize(2 * plane * n);
  for (int b = 0; b < n; ++b)
    for (int v = 0; v < 2; ++v) {
      const Image& map = v == 0 ? lefts[b] : rights[b];
      if (map.width != width() || map.height != height() || map.channels != 1)
        throw std::invalid_argument("StereoBatch: the hint of item " + std::to_string(b) + " is " +
                                    std::to_string(map.width) + "x" + std::to_string(map.height) + "x" +
                                    std::to_string(map.channels) + ", not " + std::to_string(width()) + "x" +
                                    std::to_string(height()) + "x1");
      std::copy(map.data.begin(), map.data.end(), hints.begin() + static_cast<std::ptrdiff_t>((2 * b + v) * plane));
    }
}

}  // namespace zdepth
