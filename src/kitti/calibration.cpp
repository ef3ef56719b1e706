#include "src/kitti/calibration.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "src/io/stereo_pair.h"

namespace zdepth::kitti {
namespace {

std::string CameraKey(const char* prefix, int camera) {
  if (camera < 0 || camera > 3) {
    throw std::invalid_argument(std::string("KITTI calibration: camera ") + std::to_string(camera) +
                                " is not in 0..3");
  }
  return std::string(prefix) + "0" + std::to_string(camera);
}

template <typename Fixed>
Fixed Get(const CalibrationFile& file, const std::string& key) {
  return file.Matrix(key, Fixed::RowsAtCompileTime, Fixed::ColsAtCompileTime);
}

template <typename M>
std::string Format(const M& m, int digits) {
  // Row by row, as KITTI stores matrices.
  std::vector<double> row_major;
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) row_major.push_back(m(r, c));
  }
  return FormatNumbers(row_major.data(), static_cast<int>(row_major.size()), digits);
}

}  // namespace

Eigen::Matrix4d VeloToCamCalibration::Transform() const {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = R;
  t.topRightCorner<3, 1>() = T;
  return t;
}

CamToCamCalibration CamToCamFromFile(const CalibrationFile& file) {
  CamToCamCalibration c;
  c.calib_time = file.Text("calib_time");
  c.corner_dist = file.Number("corner_dist");
  for (int k = 0; k < 4; ++k) {
    CameraCalibration& cam = c.cameras[k];
    cam.S = Get<Eigen::Vector2d>(file, CameraKey("S_", k));
    cam.K = Get<Eigen::Matrix3d>(file, CameraKey("K_", k));
    cam.D = Get<Vector5d>(file, CameraKey("D_", k));
    cam.R = Get<Eigen::Matrix3d>(file, CameraKey("R_", k));
    cam.T = Get<Eigen::Vector3d>(file, CameraKey("T_", k));
    cam.S_rect = Get<Eigen::Vector2d>(file, CameraKey("S_rect_", k));
    cam.R_rect = Get<Eigen::Matrix3d>(file, CameraKey("R_rect_", k));
    cam.P_rect = Get<Matrix34d>(file, CameraKey("P_rect_", k));
  }
  return c;
}

VeloToCamCalibration VeloToCamFromFile(const CalibrationFile& file) {
  VeloToCamCalibration c;
  c.calib_time = file.Text("calib_time");
  c.R = Get<Eigen::Matrix3d>(file, "R");
  c.T = Get<Eigen::Vector3d>(file, "T");
  c.delta_f = Get<Eigen::Vector2d>(file, "delta_f");
  c.delta_c = Get<Eigen::Vector2d>(file, "delta_c");
  return c;
}

CamToCamCalibration ReadCamToCamCalibration(const std::string& path) {
  return CamToCamFromFile(CalibrationFile::Read(path));
}

VeloToCamCalibration ReadVeloToCamCalibration(const std::string& path) {
  return VeloToCamFromFile(CalibrationFile::Read(path));
}

CalibrationFile CamToCamToFile(const CamToCamCalibration& c, int digits) {
  CalibrationFile file;
  file.Set("calib_time", c.calib_time);
  file.Set("corner_dist", FormatNumbers(&c.corner_dist, 1, digits));
  for (int k = 0; k < 4; ++k) {
    const CameraCalibration& cam = c.cameras[k];
    file.Set(CameraKey("S_", k), Format(cam.S, digits));
    file.Set(CameraKey("K_", k), Format(cam.K, digits));
    file.Set(CameraKey("D_", k), Format(cam.D, digits));
    file.Set(CameraKey("R_", k), Format(cam.R, digits));
    file.Set(CameraKey("T_", k), Format(cam.T, digits));
    file.Set(CameraKey("S_rect_", k), Format(cam.S_rect, digits));
    file.Set(CameraKey("R_rect_", k), Format(cam.R_rect, digits));
    file.Set(CameraKey("P_rect_", k), Format(cam.P_rect, digits));
  }
  return file;
}

CalibrationFile VeloToCamToFile(const VeloToCamCalibration& c, int digits) {
  CalibrationFile file;
  file.Set("calib_time", c.calib_time);
  file.Set("R", Format(c.R, digits));
  file.Set("T", Format(c.T, digits));
  file.Set("delta_f", Format(c.delta_f, digits));
  file.Set("delta_c", Format(c.delta_c, digits));
  return file;
}

void WriteCamToCamCalibration(const std::string& path, const CamToCamCalibration& calib, int digits) {
  CamToCamToFile(calib, digits).Write(path);
}

void WriteVeloToCamCalibration(const std::string& path, const VeloToCamCalibration& calib, int digits) {
  VeloToCamToFile(calib, digits).Write(path);
}

Matrix34d RectifiedProjection(const CalibrationFile& cam_to_cam, int camera) {
  return Get<Matrix34d>(cam_to_cam, CameraKey("P_rect_", camera));
}

Eigen::Matrix3d RectifyingRotation(const CalibrationFile& cam_to_cam) {
  return Get<Eigen::Matrix3d>(cam_to_cam, "R_rect_00");
}

Eigen::Vector2i RectifiedImageSize(const CalibrationFile& cam_to_cam, int camera) {
  const std::string key = CameraKey("S_rect_", camera);
  const Eigen::Vector2d s = Get<Eigen::Vector2d>(cam_to_cam, key);
  for (int i = 0; i < 2; ++i) {
    if (!(s[i] >= 1.0 && s[i] <= std::numeric_limits<int>::max() && s[i] == std::floor(s[i]))) {
      throw InputError("calibration '" + cam_to_cam.name() + "': key '" + key +
                       "': image size must be two positive whole numbers");
    }
  }
  return s.cast<int>();
}

Eigen::Matrix3d VeloToCamRotation(const CalibrationFile& velo_to_cam) {
  return Get<Eigen::Matrix3d>(velo_to_cam, "R");
}

Eigen::Vector3d VeloToCamTranslation(const CalibrationFile& velo_to_cam) {
  return Get<Eigen::Vector3d>(velo_to_cam, "T");
}

}  // namespace zdepth::kitti
