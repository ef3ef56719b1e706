#include "src/kitti/kitti_png.h"

namespace zdepth::kitti {

static_assert(kKittiPngScale == kDisparityPngScale, "KITTI uses one scale for depth and disparity");

void WriteKittiDepthPng(const std::string& path, const Image& depth) {
  WriteScaledUint16Png(path, depth, kKittiPngScale, "depth PNG");
}

Image ReadKittiDepthPng(const std::string& path) { return ReadScaledUint16Png(path, kKittiPngScale, "depth PNG"); }

Image DecodeKittiDepthPng(const std::string& bytes, const std::string& name) {
  return DecodeScaledUint16Png(bytes, kKittiPngScale, "depth PNG", name);
}

}  // namespace zdepth::kitti
