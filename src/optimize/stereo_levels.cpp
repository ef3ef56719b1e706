#include "src/optimize/stereo_levels.h"

#include "src/image/pyramid.h"

namespace zdepth {

std::vector<StereoLevel> BuildStereoLevels(const Image& left, const Image& right, int levels) {
  const std::vector<Image> lp = BuildPyramid(left, levels), rp = BuildPyramid(right, levels);
  std::vector<StereoLevel> out(levels);
  for (int k = 0; k < levels; ++k) {
    StereoLevel& s = out[k];
    s.left = std::make_shared<const Image>(lp[k]);
    s.right = std::make_shared<const Image>(rp[k]);
    s.left_grey = std::make_shared<const Image>(ToGrey(lp[k]));
    s.right_grey = std::make_shared<const Image>(ToGrey(rp[k]));
  }
  return out;
}

}  // namespace zdepth
