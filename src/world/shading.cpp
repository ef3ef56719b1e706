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

namespace {

constexpr double kFresnelF0 = 0.04;
constexpr double kPaintShininess = 300.0;
constexpr double kGlassShininess = 2000.0;
constexpr double kGroundReflectance = 0.15;

// 1 where the sun reaches the point (cast shadows from the map and from the moving cars).
double SunVisibility(const ShadingContext& ctx, const Vec3& point, const Vec3& n) {
  const Vec3 lifted = point + 0.02 * n;
  double visibility = ctx.shadows != nullptr ? ctx.shadows->Visibility(lifted) : 1.0;
  // Moving cars are not in the per-drive map: test a shadow ray against the nearby ones.
  const std::vector<Primitive>& prims = *ctx.primitives;
  SurfaceHit s;
  for (std::size_t i = ctx.first_moving; i < prims.size() && visibility > 0.0; ++i) {
    const Vec3 d = prims[i].centre - point;
    if (d.x * d.x + d.y * d.y > 400.0) continue;
    if (Intersect(prims[i], lifted, ctx.scene->light.to_sun, 1e-6, 50.0, &s)) visibility = 0.0;
  }
  return visibility;
}

// The specular part of SurfaceRadiance (shading.h) for shininess m.
Vec3 Specular(const Lighting& light, Vec3 n, const Vec3& view, double visibility, double m) {
  double cos_view = Dot(view, n);
  if (cos_view > 0.0) {  // the normal faces away from the viewer
    n = -n;
    cos_view = -cos_view;
  }
  const double c = 1.0 + cos_view;  // 1 - |v . n|
  const double fresnel = kFresnelF0 + (1.0 - kFresnelF0) * c * c * c * c * c;
  const Vec3 mirror = view - 2.0 * cos_view * n;
  Vec3 env = mirror.z >= 0.0 ? SkyRadiance(light, mirror)
                             : kGroundReflectance * (light.ambient + std::max(0.0, light.to_sun.z) * light.sun);
  const double n_dot_l = Dot(n, light.to_sun);
  if (visibility > 0.0 && n_dot_l > 0.0) {
    const Vec3 h = Normalized(light.to_sun - view);
    const double lobe = (m + 8.0) / 8.0 * std::pow(std::max(0.0, Dot(n, h)), m);
    env = env + (visibility * lobe) * light.sun;
  }
  return fresnel * env;
}

}  // namespace

Vec3 SurfaceRadiance(const ShadingContext& ctx, const RayHit& hit, const Vec3& point, double footprint,
                     const Vec3& view) {
  const Lighting& light = ctx.scene->light;
  const Vec3& n = hit.surface.normal;
  const Vec3 albedo = HitAlbedo(ctx, hit, point, footprint);
  // Sky light: the visible fraction of the upper hemisphere, (1 + n_z) / 2.
  const double sky = 0.5 * (1.0 + n.z);
  const double n_dot_l = Dot(n, light.to_sun);
  const Material material =
      hit.primitive >= 0 ? (*ctx.primitives)[hit.primitive].surface.material : Material::kAsphalt;
  const bool glossy = ctx.specular > 0.0 && (material == Material::kCarPaint || material == Material::kGlass);
  const double visibility = n_dot_l > 0.0 ? SunVisibility(ctx, point, n) : 0.0;
  const double sun = n_dot_l > 0.0 ? n_dot_l * visibility : 0.0;
  Vec3 out{albedo.x * (light.ambient.x * sky + light.sun.x * sun),
           albedo.y * (light.ambient.y * sky + light.sun.y * sun),
           albedo.z * (light.ambient.z * sky + light.sun.z * sun)};
  if (glossy) {
    const double m = material == Material::kGlass ? kGlassShininess : kPaintShininess;
    out = out + ctx.specular * Specular(light, n, view, visibility, m);
  }
  return out;
}

}  // namespace world
}  // namespace zdepth
