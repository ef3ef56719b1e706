#ifndef ZDEPTH_SRC_IO_DISPARITY_PNG_H_
#define ZDEPTH_SRC_IO_DISPARITY_PNG_H_

// Disparity maps as 16-bit PNG in KITTI's convention, so any tool can re-evaluate them:
//   stored value v = round(256 d), clamped to [1, 65535], for a pixel with a value
//   (finite d > 0, HasDisparity); v = 0 for a pixel without one. Reading gives d = v / 256
//   and 0 for v = 0. The round trip is exact to 1/512 px for 0 < d <= 65535 / 256
//   (255.996 px); larger disparities saturate, values below 1/256 px are stored as 1/256.
// Disparities are in pixels of the image they were estimated on.

#include <string>

#include "src/image/image.h"

namespace zdepth {

constexpr double kDisparityPngScale = 256.0;

// Any 1-channel map in the same encoding (value x scale as uint16, 0 = none): KITTI's
// depth benchmark stores depth in metres this way (src/kitti/kitti_png.h). `what` names
// the kind of file in the messages ("disparity PNG", "depth PNG").
void WriteScaledUint16Png(const std::string& path, const Image& map, double scale, const std::string& what);
Image ReadScaledUint16Png(const std::string& path, double scale, const std::string& what);
// The same on the bytes of a PNG file in memory; name is used in the messages.
Image DecodeScaledUint16Png(const std::string& bytes, double scale, const std::string& what,
                            const std::string& name);

// Throws std::runtime_error if disparity is not 1-channel or the file cannot be written.
void WriteDisparityPng(const std::string& path, const Image& disparity);

// Throws InputError (src/io/stereo_pair.h) naming the file if it is missing, unreadable
// or not a single-channel 16-bit image.
Image ReadDisparityPng(const std::string& path);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_DISPARITY_PNG_H_
