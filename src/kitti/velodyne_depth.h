#ifndef ZDEPTH_SRC_KITTI_VELODYNE_DEPTH_H_
#define ZDEPTH_SRC_KITTI_VELODYNE_DEPTH_H_

// Sparse ground-truth depth from a velodyne scan, computed as the community's Eigen-split
// evaluation script computes it (monodepth, utils/evaluation_utils.py, generate_depth_map,
// called by evaluate_kitti.py with vel_depth = True). The published Eigen-split numbers
// (and the paper's KITTI table) carry every quirk below, so the default reproduces them:
//
//  1. Projection: P = P_rect_0k * R_rect_00 (as 4x4) * [R|T] (as 4x4), velodyne -> pixels
//     of rectified camera k; (p0, p1, p2) = P * (x, y, z, 1); u = p0 / p2, v = p1 / p2.
//     The reflectance is ignored (the script overwrites it with the homogeneous 1).
//  2. Points are kept when the velodyne x >= 0 ("in front"), not camera Z > 0: points with
//     0 <= x < ~0.27 m lie behind the camera (p2 <= 0) and still project, mirrored.
//  3. Depth = velodyne x (vel_depth = True), not the camera Z: for KITTI's 2011_09_26 rig
//     x exceeds the rectified camera-2 Z by about 0.27 m (T_z = -0.2718 of velo-to-cam),
//     a systematic offset in every published Eigen-split error. Option kCameraZ gives
//     p2 instead, which is exactly Z in rectified camera k's frame (P_rect_0k's third row
//     is (0, 0, 1, t_z of camera k)); this is what the script computes with vel_depth = False.
//  4. Pixel = (round(u) - 1, round(v) - 1) with numpy's round: round half to even
//     (2.5 -> 2, 3.5 -> 4); the "- 1" follows KITTI's Matlab code (1-based pixel centres),
//     so a point projecting at u = 10.2 lands in column 9.
//  5. Kept when 0 <= col < width and 0 <= row < height. NaN/inf projections are dropped.
//  6. Points sharing a pixel: the script first scatters all points (numpy assignment:
//     the last point in file order wins), then, for every linear index with more than one
//     point, writes the minimum depth of that index's points into the pixel of the first
//     of them. Its linear index is row * (width - 1) + col - 1 (sub2ind with n - 1, not n),
//     so besides true duplicates the last column of row r and the first column of row r+1
//     alias: when both are hit, the pixel of whichever point comes first in the file gets
//     the minimum over both pixels' points, and the other keeps its last point's depth.
//     Option script_duplicate_aliasing = false resolves true duplicates only (nearest wins).
//  7. Finally depths < 0 are set to 0 (only possible with kCameraZ: a behind-camera point
//     in a shared pixel wins the minimum and then erases the pixel).
//  8. Image size: the script uses the shape of the image file (cv2.imread of the left image),
//     not S_rect_02; for KITTI raw they agree. The caller passes the size.
//  9. The script evaluates camera 2 for every line of the list (read_file_data appends 2
//     whatever the path says); callers choose the camera.
// The map is stored as float (the script casts its float64 map to float32); 0 = no point.

#include <vector>

#include <Eigen/Core>

#include "src/image/image.h"
#include "src/kitti/calibration.h"
#include "src/kitti/velodyne.h"

namespace zdepth::kitti {

using Matrix34d = Eigen::Matrix<double, 3, 4>;

enum class VelodyneDepthKind {
  kVelodyneX,  // the script's default (vel_depth = True): the velodyne forward coordinate
  kCameraZ,    // p2: depth along the optical axis of rectified camera k
};

struct VelodyneDepthOptions {
  VelodyneDepthKind depth = VelodyneDepthKind::kVelodyneX;
  bool script_duplicate_aliasing = true;  // quirk 6
};

// P_rect_0k * R_rect_00 * [R|T] (3x4). camera in 0..3 (std::invalid_argument otherwise).
Matrix34d VelodyneToImageProjection(const CamToCamCalibration& cam_to_cam,
                                    const VeloToCamCalibration& velo_to_cam, int camera);
// The same from parsed files, reading only P_rect_0k, R_rect_00, R and T.
Matrix34d VelodyneToImageProjection(const CalibrationFile& cam_to_cam, const CalibrationFile& velo_to_cam,
                                    int camera);

// A point kept by quirks 2, 4, 5, before duplicates are resolved.
struct ProjectedVelodynePoint {
  int col = 0;
  int row = 0;
  double depth = 0.0;  // velodyne x or p2 (per options)
  double u = 0.0;      // the unrounded projection u = p0 / p2, v = p1 / p2
  double v = 0.0;
  int index = 0;       // position in the scan
};

// The kept points in scan order (for overlays and for callers that resolve pixels themselves).
std::vector<ProjectedVelodynePoint> ProjectVelodyneScan(const std::vector<VelodynePoint>& scan,
                                                        const Matrix34d& velo_to_image, int width, int height,
                                                        VelodyneDepthKind depth = VelodyneDepthKind::kVelodyneX);

// The depth map (1 channel, width x height, metres, 0 = no point). width, height > 0,
// else std::invalid_argument.
Image VelodyneDepthMap(const std::vector<VelodynePoint>& scan, const Matrix34d& velo_to_image, int width,
                       int height, const VelodyneDepthOptions& options = {});

// numpy.round for one value: round half to even (std::nearbyint depends on the FP mode).
double RoundHalfEven(double x);

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_VELODYNE_DEPTH_H_
