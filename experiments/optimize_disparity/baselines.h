#ifndef ZDEPTH_EXPERIMENTS_OPTIMIZE_DISPARITY_BASELINES_H_
#define ZDEPTH_EXPERIMENTS_OPTIMIZE_DISPARITY_BASELINES_H_

// OpenCV's classical stereo matchers, run on the same pair as the Ceres optimiser and
// scored by the same evaluator. Parameters follow OpenCV's documentation and samples
// (samples/cpp/stereo_match.cpp, the ximgproc disparity-filtering tutorial), sized from
// the image width and the disparity range; see MatcherSettings.

#include <string>

#include "src/image/image.h"

namespace zdepth {

struct MatcherSettings {
  int num_disparities = 0;  // multiple of 16 covering [0, max_disparity]
  int sgbm_block = 0;       // odd, the largest <= width / 128, in [3, 11]
  int bm_block = 0;         // 2 * sgbm_block - 1 (9 at 641 px wide, the sample's value)
  double wls_lambda = 8000.0;
  double wls_sigma = 1.5;
};

MatcherSettings SettingsFor(int width, int max_disparity);

// Disparity in pixels, 0 where the matcher gives none (OpenCV's invalid value, and any
// disparity <= 0, which the KITTI convention cannot hold).
Image RunSgbm(const Image& left, const Image& right, const MatcherSettings& s);
Image RunBm(const Image& left, const Image& right, const MatcherSettings& s);
Image RunSgbmWls(const Image& left, const Image& right, const MatcherSettings& s);

std::string DescribeSettings(const MatcherSettings& s);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_OPTIMIZE_DISPARITY_BASELINES_H_
