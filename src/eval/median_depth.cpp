#include "src/eval/median_depth.h"

#include <cmath>
#include <vector>

#include "src/io/stereo_pair.h"
#include "src/kitti/file_list.h"
#include "src/kitti/kitti_png.h"

namespace zdepth {

MedianDepth MedianDenseDepth(const std::string& data_path, const std::string& list) {
  std::vector<std::int64_t> histogram(65536, 0);
  MedianDepth m;
  for (const kitti::StereoListEntry& e : kitti::ReadStereoList(list)) {
    kitti::KittiRawFrame frame;
    try {
      frame = kitti::ParseKittiRawPath(e.left);
    } catch (const std::invalid_argument& error) {
      throw InputError("'" + list + "': " + error.what());
    }
    const Image depth =
        kitti::ReadKittiDepthPng(kitti::ResolveDataPath(data_path, kitti::GroundTruthDepthPath(frame, frame.camera)));
    for (float z : depth.data) {
      if (z <= 0.0f) continue;
      ++histogram[static_cast<std::size_t>(std::lround(z * 256.0))];
      ++m.pixels;
    }
    ++m.frames;
  }
  if (m.pixels == 0) throw InputError("'" + list + "': no frame has a ground-truth depth pixel");
  const std::int64_t rank = (m.pixels - 1) / 2;  // 0-based rank of the lower median
  std::int64_t seen = 0;
  for (std::size_t code = 1; code < histogram.size(); ++code) {
    seen += histogram[code];
    if (seen > rank) {
      m.metres = code / 256.0;
      break;
    }
  }
  return m;
}

}  // namespace zdepth
