#include "src/world/shading.h"

#include <algorithm>
#include <cmath>

#include "src/world/hash_noise.h"

namespace zdepth {
namespace world {

Vec3 SkyRadiance(const Lighting& light, const Vec3& d) {
  const double up = std::max(0.0, d.z);
  const double w = std::sqrt(up);
  Vec3 sky = light.sky_horizon + w * (light.sky_zenith - light.sky_horizon);
  if (light.cloud_cover > 0.0 && up > 0.02) {
    // Clouds on a plane 1 km up, seen through the direction.
    const double px = d.x / up * 1e-3, py = d.y / up * 1e-3;
    const double c = FractalNoise(px, py, 0.8, 4, 1e-3 / up, light.cloud_seed);
    const double cover = std::clamp((c + 0.6 * light.cloud_cover - 0.3) * 2.0, 0.0, 1.0);
    sky = sky + cover * (Vec3{0.85, 0.85, 0.87} - sky);
  }
  return sky;
}

Vec3 HitAlbedo(const ShadingContext& ctx, const RayHit& hit, const Vec3& point, double footprint) {
  if (hit.primitive == kHitGround) {
    double u, v, paint;
    const Street& street = ctx.scene->street;
    const Surface s = street.GroundSurface(point.x, point.y, footprint, &u, &v, &paint);
    Vec3 a = Albedo(s, u, v, hit.surface.normal, footprint, ctx.photos);
    if (paint > 0.0) a = a + paint * (street.lane_mark.colour - a);
    return a;
  }
  const Primitive& p = (*ctx.primitives)[hit.primitive];
  return Albedo(p.surface, hit.surface.u, hit.surface.v, hit.surface.normal, footprint, ctx.photos);
}

Vec3 SurfaceRadiance(const ShadingContext& ctx, const RayHit& hit, const Vec3& point, double footprint) {
  const Lighting& light = ctx.scene->light;
  const Vec3& n = hit.surface.normal;
  const Vec3 albedo = HitAlbedo(ctx, hit, point, footprint);
  // Sky light: the visible fraction of the upper hemisphere, (1 + n_z) / 2.
  const double sky = 0.5 * (1.0 + n.z);
  double sun = Dot(n, light.to_sun);
  if (sun > 0.0) {
    const Vec3 lifted = point + 0.02 * n;
    sun *= ctx.shadows != nullptr ? ctx.shadows->Visibility(lifted) : 1.0;
    // Moving cars are not in the per-drive map: test a shadow ray against the nearby ones.
    const std::vector<Primitive>& prims = *ctx.primitives;
    SurfaceHit s;
    for (std::size_t i = ctx.first_moving; i < prims.size() && sun > 0.0; ++i) {
      const Vec3 d = prims[i].centre - point;
      if (d.x * d.x + d.y * d.y > 400.0) continue;
      if (Intersect(prims[i], lifted, light.to_sun, 1e-6, 50.0, &s)) sun = 0.0;
    }
  } else {
    sun = 0.0;
  }
  return {albedo.x * (light.ambient.x * sky + light.sun.x * sun),
          albedo.y * (light.ambient.y * sky + light.sun.y * sun),
          albedo.z * (light.ambient.z * sky + light.sun.z * sun)};
}

}  // namespace world
}  // namespace zdepth
