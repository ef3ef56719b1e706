#ifndef ZDEPTH_SRC_KITTI_KITTI_PNG_H_
#define ZDEPTH_SRC_KITTI_KITTI_PNG_H_

// KITTI's 16-bit PNG maps, both with one grey uint16 channel and 0 = no value:
//   depth (depth benchmark, proj_depth/groundtruth): uint16 = depth in metres x 256;
//   disparity (stereo 2012/2015, disp_noc_0 / disp_occ_0): uint16 = disparity in pixels
//     x 256 at the image's own width.
// Both use the codec of src/io/disparity_png.h: writing stores round(256 v) clamped to
// [1, 65535] for finite v > 0 and 0 otherwise (so depths beyond 255.996 m saturate);
// reading gives v = stored / 256, and 0 for 0. Reading rejects (InputError naming the
// file) missing or corrupt files, 8-bit images and colour or grey-alpha images.
// Disparity: ReadDisparityPng / WriteDisparityPng (src/io/disparity_png.h).

#include <string>

#include "src/image/image.h"
#include "src/io/disparity_png.h"

namespace zdepth::kitti {

constexpr double kKittiPngScale = 256.0;

// depth: 1 channel, metres. Throws std::runtime_error naming the file if it cannot be written.
void WriteKittiDepthPng(const std::string& path, const Image& depth);
Image ReadKittiDepthPng(const std::string& path);
// The same on PNG bytes in memory; name is used in the messages.
Image DecodeKittiDepthPng(const std::string& bytes, const std::string& name);

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_KITTI_PNG_H_
