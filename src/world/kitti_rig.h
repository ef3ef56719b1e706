#ifndef ZDEPTH_SRC_WORLD_KITTI_RIG_H_
#define ZDEPTH_SRC_WORLD_KITTI_RIG_H_

// The synthetic car's sensor rig: KITTI's 2011_09_26 calibration (calib_cam_to_cam.txt and
// calib_velo_to_cam.txt of the raw data), and the geometry the renderer derives from it.
//
// Frames (as KITTI defines them):
//   velodyne: x forward, y left, z up; level, kVelodyneHeight above the ground;
//   camera 0: x' = R * x_velo + T ([R|T] of calib_velo_to_cam);
//   rectified camera 0: x_rect = R_rect_00 * x';
//   rectified camera k: pixel ~ P_rect_0k * [x_rect; 1]; its depth Z is row 3 of that.
// Images image_02 / image_03 are rendered in the rectified frames of cameras 2 and 3, so a
// velodyne point lands on its pixel only through [R|T], R_rect_00 and P_rect_0k.
//
// Pixel convention: pixel column i (0-based) is centred at u = i + 1 in P_rect coordinates
// (row j at v = j + 1). That is MATLAB's 1-based convention of KITTI's devkit, and the one
// under which the community's evaluation script's pixel (round(u) - 1, round(v) - 1) is the
// pixel nearest to the projection.

#include "src/kitti/calibration.h"
#include "src/world/vec3.h"

namespace zdepth {
namespace world {

constexpr double kVelodyneHeight = 1.73;  // KITTI's Velodyne mount height (m)
constexpr int kKittiWidth = 1242;
constexpr int kKittiHeight = 375;

// KITTI 2011_09_26 values of calib_cam_to_cam.txt. At width x height other than
// 1242 x 375 the rectified projections P_rect_0k are rescaled so that the image area maps
// onto the same field of view (u' - 0.5 = sx (u - 0.5), sx = width / 1242, likewise v),
// and S_rect_0k is the new size; every other value is KITTI's.
kitti::CamToCamCalibration Kitti20110926CamToCam(int width, int height);
// KITTI 2011_09_26 calib_velo_to_cam.txt.
kitti::VeloToCamCalibration Kitti20110926VeloToCam();

// A rectified camera of the rig, as the renderer uses it.
struct RectifiedCamera {
  double fx, fy, cx, cy;  // from P_rect_0k
  Vec3 centre;            // optical centre in the rectified camera-0 frame: -t, P = K [I | t]
  double tz;              // t_z: depth Z_k = Z_rect0 + tz
  int width, height;
};

RectifiedCamera CameraFromProjection(const kitti::Matrix34d& P, int width, int height);

// Velodyne -> rectified camera 0: R_rect_00 * [R|T].
Rigid VelodyneToRectified(const kitti::CamToCamCalibration& cam_to_cam,
                          const kitti::VeloToCamCalibration& velo_to_cam);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_KITTI_RIG_H_
