#ifndef ZDEPTH_SRC_KITTI_FOCAL_BASELINE_H_
#define ZDEPTH_SRC_KITTI_FOCAL_BASELINE_H_

// Focal length and stereo baseline of KITTI's colour pair, as the Eigen-split evaluation
// computes them (monodepth, get_focal_length_baseline): with P_rect_0k = K [I | t_k] and
// K(0,0) = f, P_rect_0k(0,3) = f t_k,x, so camera k sits at x = P(0,3) / -P(0,0) from the
// rectified camera 0; baseline = b3 - b2 (about 0.532 m for 2011_09_26: b2 = -0.06 m,
// b3 = +0.47 m) and the focal length is P_rect_0k(0,0) of the evaluated camera.
// Predicted depth = baseline * focal / (disparity in pixels at the image's width).
//
// The KITTI 2015 stereo split instead uses a fixed baseline of 0.54 m and a focal length
// looked up from the image width (convert_disps_to_depths_kitti): KittiStereoFocalForWidth.

#include <Eigen/Core>

#include "src/kitti/calib_file.h"

namespace zdepth::kitti {

struct FocalBaseline {
  double focal = 0.0;     // pixels
  double baseline = 0.0;  // metres
};

// camera 2 or 3 (std::invalid_argument otherwise; the script has no other case). Throws
// std::invalid_argument if P_rect_02(0,0) or P_rect_03(0,0) is not positive and finite.
FocalBaseline FocalLengthBaseline(const Eigen::Matrix<double, 3, 4>& p_rect_02,
                                  const Eigen::Matrix<double, 3, 4>& p_rect_03, int camera = 2);
// From a parsed calib_cam_to_cam.txt (keys P_rect_02, P_rect_03; errors as CalibrationFile's).
FocalBaseline FocalLengthBaseline(const CalibrationFile& cam_to_cam, int camera = 2);

constexpr double kKittiStereoBaseline = 0.54;  // metres, the stereo split's fixed value
// The stereo split's width -> focal table: 1242 -> 721.5377, 1241 -> 718.856,
// 1224 -> 707.0493, 1238 -> 718.3351 (px). Throws std::invalid_argument for other widths.
double KittiStereoFocalForWidth(int width);

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_FOCAL_BASELINE_H_
