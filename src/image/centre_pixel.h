#ifndef ZDEPTH_SRC_IMAGE_CENTRE_PIXEL_H_
#define ZDEPTH_SRC_IMAGE_CENTRE_PIXEL_H_

// Reading a full-size map (a GT) on a coarser grid without averaging: pixel i of a grid of
// `level` pixels along an axis reads the full-size pixel at its centre, so a depth edge stays
// an edge and a 12 px pole at 1242 px keeps its 2-3 columns at 256.

#include <algorithm>

namespace zdepth {

// The full-size index (of `full` along the axis) at the centre of grid pixel i, clamped.
inline int CentrePixel(int i, int level, int full) {
  return std::min(full - 1, static_cast<int>((i + 0.5) * full / level));
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_CENTRE_PIXEL_H_
