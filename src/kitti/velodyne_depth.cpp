#include "src/kitti/velodyne_depth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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

// Stored as float at once: float32 conversion is monotonic, so the minimum of converted
// depths is the converted minimum, as in the script (float64 map, then astype(float32)).
static float ToFloat(double d) {
  // Beyond float's range astype gives inf; a plain cast would be undefined behaviour.
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  return d > kFloatMax ? std::numeric_limits<float>::infinity() : static_cast<float>(d);
}

Image VelodyneDepthMap(const std::vector<VelodynePoint>& scan, const Matrix34d& velo_to_image, int width,
                       int height, const VelodyneDepthOptions& options) {
  const std::vector<ProjectedVelodynePoint> points =
      ProjectVelodyneScan(scan, velo_to_image, width, height, options.depth);
  Image map(width, height, 1);
  const auto pixel = [&](const ProjectedVelodynePoint& p) -> float& { return map.at(0, p.row, p.col); };
  // Scatter in scan order: the last point of a pixel wins (numpy fancy assignment).
  for (const ProjectedVelodynePoint& p : points) pixel(p) = ToFloat(p.depth);

  // Groups of points by the script's linear index (quirk 6) or by pixel; sorting by
  // (group, scan position) puts each group's first point at the front of its run.
  std::vector<std::pair<std::int64_t, std::size_t>> order;
  order.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ProjectedVelodynePoint& p = points[i];
    const std::int64_t group = options.script_duplicate_aliasing
                                   ? static_cast<std::int64_t>(p.row) * (width - 1) + p.col - 1
                                   : static_cast<std::int64_t>(p.row) * width + p.col;
    order.emplace_back(group, i);
  }
  std::sort(order.begin(), order.end());
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    double minimum = points[order[begin].second].depth;
    while (end < order.size() && order[end].first == order[begin].first) {
      minimum = std::min(minimum, points[order[end].second].depth);
      ++end;
    }
    if (end - begin > 1) pixel(points[order[begin].second]) = ToFloat(minimum);
    begin = end;
  }
  for (float& v : map.data) v = v < 0.0f ? 0.0f : v;
  return map;
}

}  // namespace zdepth::kitti
