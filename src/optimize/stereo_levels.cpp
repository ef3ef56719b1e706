#include "src/optimize/stereo_levels.h"

#include <algorithm>

#include "src/image/pyramid.h"

namespace zdepth {

Image MirrorColumns(const Image& image) {
  Image out(image.width, image.height, image.channels);
  for (int c = 0; c < image.channels; ++c)
    for (int y = 0; y < image.height; ++y) std::reverse_copy(image.row(c, y), image.row(c, y) + image.width, out.row(c, y));
  return out;
}

std::vector<StereoLevel> BuildStereoLevels(const Image& left, const Image& right, int levels) {
  const std::vector<Image> lp = BuildPyramid(left, levels), rp = BuildPyramid(right, levels);
  std::vector<StereoLevel> out(levels);
  for (int k = 0; k < levels; ++k) {
    StereoLevel& s = out[k];
    s.left = std::make_shared<const Image>(lp[k]);
    s.right = std::make_shared<const Image>(rp[k]);
    const Image lg = ToGrey(lp[k]), rg = ToGrey(rp[k]);
    s.left_grey = std::make_shared<const Image>(lg);
    s.right_grey = std::make_shared<const Image>(rg);
    s.left_grey_mirrored = std::make_shared<const Image>(MirrorColumns(lg));
    s.right_grey_mirrored = std::make_shared<const Image>(MirrorColumns(rg));
  }
  return out;
}

}  // namespace zdepth
