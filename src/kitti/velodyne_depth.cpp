#include "src/kitti/velodyne_depth.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace zdepth::kitti {
namespace {

Matrix34d Compose(const Matrix34d& p_rect, const Eigen::Matrix3d& r_rect, const Eigen::Matrix3d& r,
                  const Eigen::Vector3d& t) {
  Eigen::Matrix4d rect = Eigen::Matrix4d::Identity();
  rect.topLeftCorner<3, 3>() = r_rect;
  Eigen::Matrix4d velo_to_cam = Eigen::Matrix4d::Identity();
  velo_to_cam.topLeftCorner<3, 3>() = r;
  velo_to_cam.topRightCorner<3, 1>() = t;
  // Same association as the script: (P_rect * R_rect) * velo_to_cam.
  const Matrix34d p_r = p_rect * rect;
  return p_r * velo_to_cam;
}

void CheckCamera(int camera) {
  if (camera < 0 || camera > 3) {
    throw std::invalid_argument("VelodyneToImageProjection: camera " + std::to_string(camera) + " is not in 0..3");
  }
}

}  // namespace

double RoundHalfEven(double x) {
  if (!std::isfinite(x)) return x;
  const double r = std::round(x);  // half away from zero
  if (std::abs(x - std::trunc(x)) == 0.5) return 2.0 * std::round(x / 2.0);
  return r;
}

Matrix34d VelodyneToImageProjection(const CamToCamCalibration& cam_to_cam, const VeloToCamCalibration& velo_to_cam,
                                    int camera) {
  CheckCamera(camera);
  return Compose(cam_to_cam.cameras[camera].P_rect, cam_to_cam.cameras[0].R_rect, velo_to_cam.R, velo_to_cam.T);
}

Matrix34d VelodyneToImageProjection(const CalibrationFile& cam_to_cam, const CalibrationFile& velo_to_cam,
                                    int camera) {
  CheckCamera(camera);
  return Compose(RectifiedProjection(cam_to_cam, camera), RectifyingRotation(cam_to_cam),
                 VeloToCamRotation(velo_to_cam), VeloToCamTranslation(velo_to_cam));
}

std::vector<ProjectedVelodynePoint> ProjectVelodyneScan(const std::vector<VelodynePoint>& scan,
                                                        const Matrix34d& velo_to_image, int width, int height,
                                                        VelodyneDepthKind depth) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("ProjectVelodyneScan: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " must be positive");
  }
  std::vector<ProjectedVelodynePoint> kept;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const VelodynePoint& s = scan[i];
    if (!(s.x >= 0.0f)) continue;  // quirk 2 (NaN fails too, as in numpy)
    const Eigen::Vector4d x(s.x, s.y, s.z, 1.0);
    const Eigen::Vector3d p = velo_to_image * x;
    const double u = p[0] / p[2];
    const double v = p[1] / p[2];
    const double col = RoundHalfEven(u) - 1.0;
    const double row = RoundHalfEven(v) - 1.0;
    // Written so that NaN fails every comparison, as numpy's mask does.
    if (!(col >= 0.0 && row >= 0.0 && col < width && row < height)) continue;
    ProjectedVelodynePoint q;
    q.col = static_cast<int>(col);
    q.row = static_cast<int>(row);
    q.depth = depth == VelodyneDepthKind::kVelodyneX ? static_cast<double>(s.x) : p[2];
    q.u = u;
    q.v = v;
    q.index = static_cast<int>(i);
    kept.push_back(q);
  }
  return kept;
}

Image VelodyneDepthMap(const std::vector<VelodynePoint>& scan, const Matrix34d& velo_to_image, int width,
                       int height, const VelodyneDepthOptions& options) {
  const std::vector<ProjectedVelodynePoint> points =
      ProjectVelodyneScan(scan, velo_to_image, width, height, options.depth);
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<double> depth(pixels, 0.0);
  // Scatter: the last point of a pixel wins.
  for (const ProjectedVelodynePoint& p : points) depth[static_cast<std::size_t>(p.row) * width + p.col] = p.depth;

  // Groups by the script's linear index (quirk 6) or by pixel.
  const auto group_of = [&](const ProjectedVelodynePoint& p) -> std::int64_t {
    if (options.script_duplicate_aliasing) {
      return static_cast<std::int64_t>(p.row) * (width - 1) + p.col - 1 + 1;  // + 1: index -1 exists
    }
    return static_cast<std::int64_t>(p.row) * width + p.col;
  };
  const std::size_t groups = pixels + 1;
  std::vector<int> count(groups, 0);
  std::vector<int> first(groups, -1);
  std::vector<double> minimum(groups, 0.0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t g = static_cast<std::size_t>(group_of(points[i]));
    if (count[g]++ == 0) {
      first[g] = static_cast<int>(i);
      minimum[g] = points[i].depth;
    } else if (points[i].depth < minimum[g]) {
      minimum[g] = points[i].depth;
    }
  }
  for (std::size_t g = 0; g < groups; ++g) {
    if (count[g] < 2) continue;
    const ProjectedVelodynePoint& p = points[static_cast<std::size_t>(first[g])];
    depth[static_cast<std::size_t>(p.row) * width + p.col] = minimum[g];
  }

  Image map(width, height, 1);
  for (std::size_t i = 0; i < pixels; ++i) map.data[i] = depth[i] < 0.0 ? 0.0f : static_cast<float>(depth[i]);
  return map;
}

}  // namespace zdepth::kitti
