#include "src/world/velodyne_scanner.h"

#include <cmath>
#include <memory>

#include "src/world/hash_noise.h"
#include "src/world/ray_caster.h"
#include "src/world/view_index.h"

namespace zdepth {
namespace world {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;

// Four virtual pinhole sectors of 90 degrees around the sensor carry the spatial index.
constexpr int kSectorWidth = 512, kSectorHeight = 128;
constexpr double kTanLow = -0.1, kTanHigh = 0.7;  // view y / z range: elevations +2 .. -24.9 at +-45

View SectorView(const Rigid& world_from_velo, int sector) {
  const double a = sector * 90.0 * kDeg;
  Mat3 view_from_velo;
  const double rows[3][3] = {{std::sin(a), -std::cos(a), 0.0}, {0.0, 0.0, -1.0}, {std::cos(a), std::sin(a), 0.0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) view_from_velo.m[i][j] = rows[i][j];
  View v;
  v.origin = world_from_velo.t;
  v.R = view_from_velo * Transposed(world_from_velo.R);
  v.width = kSectorWidth;
  v.height = kSectorHeight;
  v.fx = 0.5 * kSectorWidth / std::tan(46.0 * kDeg);
  v.cx = 0.5 * kSectorWidth - 0.5;
  v.fy = kSectorHeight / (kTanHigh - kTanLow);
  v.cy = -0.5 - kTanLow * v.fy;
  v.near = 0.05;
  return v;
}

}  // namespace

std::vector<double> VelodyneElevations() {
  std::vector<double> e;
  for (int i = 0; i < 32; ++i) e.push_back(2.0 - i * (10.33 / 31.0));
  for (int i = 0; i < 32; ++i) e.push_back(-8.83 - i * ((24.9 - 8.83) / 31.0));
  return e;
}

std::vector<float> ScanVelodyne(const StreetScene& scene, const std::vector<Primitive>& primitives,
                                const Rigid& world_from_velo, const VelodyneSettings& settings,
                                std::uint64_t noise_seed) {
  std::vector<std::unique_ptr<ViewIndex>> sectors;
  for (int k = 0; k < 4; ++k)
    sectors.push_back(std::make_unique<ViewIndex>(SectorView(world_from_velo, k), primitives, 8));
  const std::vector<double> elevations = VelodyneElevations();
  const int steps = static_cast<int>(std::lround(360.0 / settings.azimuth_step_deg));
  const int beams = static_cast<int>(elevations.size());
  // One slot per firing, filled in parallel, compacted in firing order afterwards.
  std::vector<float> slots(static_cast<std::size_t>(steps) * beams * 4, 0.0f);
  std::vector<unsigned char> valid(static_cast<std::size_t>(steps) * beams, 0);
#pragma omp parallel for schedule(dynamic, 32)
  for (int a = 0; a < steps; ++a) {
    const double azimuth = a * settings.azimuth_step_deg * kDeg;
    int sector = static_cast<int>(std::floor((azimuth + 45.0 * kDeg) / (90.0 * kDeg))) % 4;
    const ViewIndex& index = *sectors[sector];
    const View& view = index.view();
    for (int b = 0; b < beams; ++b) {
      const double e = elevations[b] * kDeg;
      const Vec3 d_velo{std::cos(e) * std::cos(azimuth), std::cos(e) * std::sin(azimuth), std::sin(e)};
      const Vec3 d = world_from_velo.R * d_velo;
      const Vec3 q = view.R * d;
      const double x = view.fx * q.x / q.z + view.cx, y = view.fy * q.y / q.z + view.cy;
      const RayHit hit = CastRay(index, primitives, view.origin, d, x, y, q.z, settings.max_range);
      if (hit.primitive == kHitNothing) continue;
      const std::size_t k = static_cast<std::size_t>(a) * beams + b;
      const double range = hit.surface.t + settings.range_noise * ToGaussian(Hash(noise_seed, k));
      if (range < settings.min_range || range > settings.max_range) continue;
      double reflectance;
      if (hit.primitive == kHitGround) {
        const Vec3 p = view.origin + hit.surface.t * d;
        double u, v, paint;
        const Surface s = scene.street.GroundSurface(p.x, p.y, 0.05, &u, &v, &paint);
        reflectance = Reflectance(s) + paint * (Reflectance(scene.street.lane_mark) - Reflectance(s));
      } else {
        reflectance = Reflectance(primitives[hit.primitive].surface);
      }
      float* out = &slots[4 * k];
      out[0] = static_cast<float>(range * d_velo.x);
      out[1] = static_cast<float>(range * d_velo.y);
      out[2] = static_cast<float>(range * d_velo.z);
      out[3] = static_cast<float>(reflectance);
      valid[k] = 1;
    }
  }
  std::vector<float> points;
  points.reserve(slots.size());
  for (std::size_t k = 0; k < valid.size(); ++k)
    if (valid[k]) points.insert(points.end(), &slots[4 * k], &slots[4 * k + 4]);
  return points;
}

}  // namespace world
}  // namespace zdepth
