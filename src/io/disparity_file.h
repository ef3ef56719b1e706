#ifndef ZDEPTH_SRC_IO_DISPARITY_FILE_H_
#define ZDEPTH_SRC_IO_DISPARITY_FILE_H_

// A disparity map from any of the files the benchmarks exchange, by extension:
//   .png  8- or 16-bit, 1 channel: d = stored / scale, 0 = unknown (KITTI and our own
//         PNGs: 16-bit, scale 256; Middlebury 2001-2006 GT: 8-bit, scale 1 or 4);
//   .pfm  float (src/io/pfm.h): d = stored / scale; +inf (Middlebury's "unknown") and other
//         non-finite values become 0 = unknown;
//   .npy  float32 (H, W) or (1, H, W) (src/kitti/npy.h): d = stored / scale.
// scale = 0 picks the format's usual one: 256 for a 16-bit PNG, 1 otherwise.
// Errors are InputError naming the file (missing, unreadable, colour, wrong rank or dtype,
// more than one image in an .npy, an unknown extension, a negative scale).

#include <string>

#include "src/image/image.h"

namespace zdepth {

Image ReadDisparityFile(const std::string& path, double scale, const std::string& what);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_DISPARITY_FILE_H_
