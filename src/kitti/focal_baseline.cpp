#include "src/kitti/focal_baseline.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "src/io/stereo_pair.h"
#include "src/kitti/calibration.h"

namespace zdepth::kitti {

FocalBaseline FocalLengthBaseline(const Eigen::Matrix<double, 3, 4>& p2, const Eigen::Matrix<double, 3, 4>& p3,
                                  int camera) {
  if (camera != 2 && camera != 3) {
    throw std::invalid_argument("FocalLengthBaseline: camera " + std::to_string(camera) + " is not 2 or 3");
  }
  for (const auto* p : {&p2, &p3}) {
    if (!((*p)(0, 0) > 0.0) || !std::isfinite((*p)(0, 0))) {
      throw std::invalid_argument("FocalLengthBaseline: P_rect(0,0) must be a positive focal length");
    }
  }
  const double b2 = p2(0, 3) / -p2(0, 0);
  const double b3 = p3(0, 3) / -p3(0, 0);
  return {camera == 2 ? p2(0, 0) : p3(0, 0), b3 - b2};
}

FocalBaseline FocalLengthBaseline(const CalibrationFile& cam_to_cam, int camera) {
  const Matrix34d p2 = RectifiedProjection(cam_to_cam, 2);
  const Matrix34d p3 = RectifiedProjection(cam_to_cam, 3);
  if (camera == 2 || camera == 3) {
    for (const char* key : {"P_rect_02", "P_rect_03"}) {
      const double f = (key[8] == '2' ? p2 : p3)(0, 0);
      if (!(f > 0.0)) {
        throw InputError("calibration '" + cam_to_cam.name() + "': key '" + key +
                         "': focal length P(0,0) must be positive");
      }
    }
  }
  return FocalLengthBaseline(p2, p3, camera);
}

double KittiStereoFocalForWidth(int width) {
  switch (width) {
    case 1242: return 721.5377;
    case 1241: return 718.856;
    case 1224: return 707.0493;
    case 1238: return 718.3351;
    default:
      throw std::invalid_argument("KittiStereoFocalForWidth: no KITTI focal length for width " + std::to_string(width) +
                                  " (known: 1224, 1238, 1241, 1242)");
  }
}

}  // namespace zdepth::kitti
