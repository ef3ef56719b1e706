#ifndef ZDEPTH_SRC_KITTI_CALIBRATION_H_
#define ZDEPTH_SRC_KITTI_CALIBRATION_H_

// KITTI raw calibration, typed (Geiger et al., "Vision meets Robotics: The KITTI Dataset",
// IJRR 2013, section "Calibration"):
//   calib_cam_to_cam.txt: calib_time, corner_dist, and for cameras 00..03
//     S_0k (2: unrectified width, height), K_0k (3x3), D_0k (5 distortion coefficients),
//     R_0k (3x3), T_0k (3): camera 00 -> camera k,
//     S_rect_0k (2: rectified width, height), R_rect_0k (3x3), P_rect_0k (3x4: rectified
//     camera 00 coordinates -> pixels of rectified camera k).
//   calib_velo_to_cam.txt: calib_time, R (3x3), T (3): velodyne -> camera 00 (unrectified),
//     delta_f (2), delta_c (2).
// A point X_velo reaches pixel space of camera k as P_rect_0k * R_rect_00 * [R|T] * X_velo
// (IJRR 2013, Eq. 7); R_rect_00 is the rectifying rotation for all cameras.
// Matrices are stored row by row in the files.

#include <array>
#include <string>

#include <Eigen/Core>

#include "src/kitti/calib_file.h"

namespace zdepth::kitti {

using Matrix34d = Eigen::Matrix<double, 3, 4>;
using Vector5d = Eigen::Matrix<double, 5, 1>;

struct CameraCalibration {  // the keys *_0k of one camera k
  Eigen::Vector2d S = Eigen::Vector2d::Zero();
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Vector5d D = Vector5d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  Eigen::Vector2d S_rect = Eigen::Vector2d::Zero();
  Eigen::Matrix3d R_rect = Eigen::Matrix3d::Identity();
  Matrix34d P_rect = Matrix34d::Zero();
};

struct CamToCamCalibration {
  std::string calib_time;  // e.g. "09-Jan-2012 13:57:47"
  double corner_dist = 0.0;
  std::array<CameraCalibration, 4> cameras;  // index k = camera 0k
};

struct VeloToCamCalibration {
  std::string calib_time;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  Eigen::Vector2d delta_f = Eigen::Vector2d::Zero();
  Eigen::Vector2d delta_c = Eigen::Vector2d::Zero();

  // [R T; 0 0 0 1]: velodyne -> camera 00.
  Eigen::Matrix4d Transform() const;
};

// Every key listed above is required; other keys are ignored. Throws InputError naming
// the file and the key (missing key, malformed number, wrong count).
CamToCamCalibration ReadCamToCamCalibration(const std::string& path);
CamToCamCalibration CamToCamFromFile(const CalibrationFile& file);
VeloToCamCalibration ReadVeloToCamCalibration(const std::string& path);
VeloToCamCalibration VeloToCamFromFile(const CalibrationFile& file);

// Writes every key KITTI writes, in KITTI's order, numbers as printf "%.<digits>e"
// (digits = 6 is KITTI's own format; 16 makes read-back bit-exact). Throws
// std::runtime_error naming the file if it cannot be written.
CalibrationFile CamToCamToFile(const CamToCamCalibration& calib, int digits = 6);
CalibrationFile VeloToCamToFile(const VeloToCamCalibration& calib, int digits = 6);
void WriteCamToCamCalibration(const std::string& path, const CamToCamCalibration& calib, int digits = 6);
void WriteVeloToCamCalibration(const std::string& path, const VeloToCamCalibration& calib, int digits = 6);

// Single-key accessors on a parsed file: they need only their key, so they also work on
// files that lack the others (what the evaluation script reads). camera in 0..3, else
// std::invalid_argument. Errors as CalibrationFile's.
Matrix34d RectifiedProjection(const CalibrationFile& cam_to_cam, int camera);  // P_rect_0k
Eigen::Matrix3d RectifyingRotation(const CalibrationFile& cam_to_cam);         // R_rect_00
// S_rect_0k as integers (width, height): both must be positive whole numbers.
Eigen::Vector2i RectifiedImageSize(const CalibrationFile& cam_to_cam, int camera);
Eigen::Matrix3d VeloToCamRotation(const CalibrationFile& velo_to_cam);     // R
Eigen::Vector3d VeloToCamTranslation(const CalibrationFile& velo_to_cam);  // T

// The file names inside a KITTI date folder.
constexpr const char* kCamToCamFileName = "calib_cam_to_cam.txt";
constexpr const char* kVeloToCamFileName = "calib_velo_to_cam.txt";

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_CALIBRATION_H_
