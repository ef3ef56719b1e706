#include "experiments/optimize_disparity/baselines.h"

#include <algorithm>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/disparity_filter.hpp>

#include "src/image/cv_convert.h"

namespace zdepth {
namespace {

// OpenCV returns disparity * 16 in CV_16S; invalid pixels hold (minDisparity - 1) * 16.
Image FromFixedPoint(const cv::Mat& disparity16) {
  Image out(disparity16.cols, disparity16.rows, 1, 0.0f);
  for (int y = 0; y < disparity16.rows; ++y) {
    const int16_t* v = disparity16.ptr<int16_t>(y);
    for (int x = 0; x < disparity16.cols; ++x) out.at(0, y, x) = v[x] > 0 ? v[x] / 16.0f : 0.0f;
  }
  return out;
}

// The documented recommendation P1 = 8 cn b^2, P2 = 32 cn b^2 for cn = 3 colour channels,
// uniqueness 10 %, speckle filtering of components under 100 px varying by <= 2 px,
// left-right check tolerance 1 px.
cv::Ptr<cv::StereoSGBM> MakeSgbm(const MatcherSettings& s) {
  const int b = s.sgbm_block;
  return cv::StereoSGBM::create(0, s.num_disparities, b, 8 * 3 * b * b, 32 * 3 * b * b,
                                /*disp12MaxDiff=*/1, /*preFilterCap=*/63, /*uniquenessRatio=*/10,
                                /*speckleWindowSize=*/100, /*speckleRange=*/2,
                                cv::StereoSGBM::MODE_SGBM_3WAY);
}

}  // namespace

MatcherSettings SettingsFor(int width, int max_disparity) {
  MatcherSettings s;
  s.num_disparities = std::max(16, (max_disparity + 1 + 15) / 16 * 16);
  int b = width / 128;
  if (b % 2 == 0) --b;
  s.sgbm_block = std::clamp(b, 3, 11);
  s.bm_block = 2 * s.sgbm_block - 1;
  return s;
}

Image RunSgbm(const Image& left, const Image& right, const MatcherSettings& s) {
  cv::Mat disparity;
  MakeSgbm(s)->compute(ToMat8U(left), ToMat8U(right), disparity);
  return FromFixedPoint(disparity);
}

// StereoBM works on grey images; texture threshold 10, uniqueness 15 %, prefilter cap 31
// and the same speckle / left-right settings as SGBM (stereo_match.cpp's choices).
Image RunBm(const Image& left, const Image& right, const MatcherSettings& s) {
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(s.num_disparities, s.bm_block);
  bm->setPreFilterCap(31);
  bm->setTextureThreshold(10);
  bm->setUniquenessRatio(15);
  bm->setSpeckleWindowSize(100);
  bm->setSpeckleRange(2);
  bm->setDisp12MaxDiff(1);
  cv::Mat disparity;
  bm->compute(ToMat8U(ToGrey(left)), ToMat8U(ToGrey(right)), disparity);
  return FromFixedPoint(disparity);
}

// The ximgproc tutorial's pipeline: the SGBM above for the left view, its mirror
// (createRightMatcher) for the right view, then the confidence-aware weighted least
// squares filter guided by the left image (lambda 8000, sigma_color 1.5).
Image RunSgbmWls(const Image& left, const Image& right, const MatcherSettings& s) {
  cv::Ptr<cv::StereoSGBM> left_matcher = MakeSgbm(s);
  cv::Ptr<cv::StereoMatcher> right_matcher = cv::ximgproc::createRightMatcher(left_matcher);
  cv::Ptr<cv::ximgproc::DisparityWLSFilter> wls = cv::ximgproc::createDisparityWLSFilter(left_matcher);
  wls->setLambda(s.wls_lambda);
  wls->setSigmaColor(s.wls_sigma);
  const cv::Mat l = ToMat8U(left), r = ToMat8U(right);
  cv::Mat left_disparity, right_disparity, filtered;
  left_matcher->compute(l, r, left_disparity);
  right_matcher->compute(r, l, right_disparity);
  wls->filter(left_disparity, l, filtered, right_disparity);
  return FromFixedPoint(filtered);
}

std::string DescribeSettings(const MatcherSettings& s) {
  const int b = s.sgbm_block;
  std::ostringstream o;
  o << "SGBM 3-way: numDisparities " << s.num_disparities << ", blockSize " << b << ", P1 " << 24 * b * b
    << ", P2 " << 96 * b * b << ", disp12MaxDiff 1, preFilterCap 63, uniquenessRatio 10, "
    << "speckleWindowSize 100, speckleRange 2; BM: blockSize " << s.bm_block
    << ", preFilterCap 31, textureThreshold 10, uniquenessRatio 15, speckle 100/2, disp12MaxDiff 1; "
    << "WLS: lambda " << s.wls_lambda << ", sigmaColor " << s.wls_sigma << ", right matcher from "
    << "createRightMatcher(SGBM)";
  return o.str();
}

}  // namespace zdepth
