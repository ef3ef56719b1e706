#ifndef ZDEPTH_SRC_IMAGE_BILINEAR_RESIZE_H_
#define ZDEPTH_SRC_IMAGE_BILINEAR_RESIZE_H_

// Bilinear resizing of a 1-channel map exactly as cv2.resize(..., interpolation=
// cv2.INTER_LINEAR) does it (it is the same OpenCV call): pixel centres aligned,
// source x = (x + 0.5) * W_in / W_out - 0.5 clamped to the border. This is how monodepth's
// evaluation brings a network's disparities to the ground truth's size.

#include "src/image/image.h"

namespace zdepth {

// Throws std::invalid_argument if map is not 1-channel or empty, or the size is not positive.
Image ResizeBilinear(const Image& map, int width, int height);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_BILINEAR_RESIZE_H_
