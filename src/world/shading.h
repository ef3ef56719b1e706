#ifndef ZDEPTH_SRC_WORLD_SHADING_H_
#define ZDEPTH_SRC_WORLD_SHADING_H_

// Radiance of what a ray hits: Lambertian surfaces under one sun (with cast shadows) and a
// sky, and the sky itself. Linear units; the camera model (photometric_camera.h) turns
// radiance into pixel values.

#include <cstddef>
#include <vector>

#include "src/world/primitive.h"
#include "src/world/ray_caster.h"
#include "src/world/street_scene.h"
#include "src/world/sun_shadow_map.h"
#include "src/world/texture_library.h"

namespace zdepth {
namespace world {

struct ShadingContext {
  const StreetScene* scene = nullptr;
  const std::vector<Primitive>* primitives = nullptr;
  std::size_t first_moving = 0;  // primitives[first_moving..] are moving cars (not in the map)
  const SunShadowMap* shadows = nullptr;
  const TextureLibrary* photos = nullptr;
  // Strength of the view-dependent highlights on car paint and glass (--specular; 0 = every
  // surface Lambertian, the default world).
  double specular = 0.0;
};

// Sky radiance in world direction d (unit): horizon-to-zenith gradient and soft clouds.
Vec3 SkyRadiance(const Lighting& light, const Vec3& d);

// Albedo at a hit (ground surfaces come from the street layout).
Vec3 HitAlbedo(const ShadingContext& context, const RayHit& hit, const Vec3& point, double footprint);

// Radiance leaving a hit towards the viewer: albedo * (ambient * sky fraction +
// sun * max(0, n . l) * sun visibility), the diffuse part, plus on car paint and glass the
// specular part, which depends on the unit view direction v (eye to point) and so differs
// between the two cameras:
//   specular * F (L_env(r) + sun * visibility * (m + 8) / 8 * max(0, n . h)^m)
// with n facing the viewer, r = v - 2 (v . n) n the mirror direction, h = unit(l - v),
// Schlick's F = F0 + (1 - F0) (1 - |v . n|)^5, F0 = 0.04 (clear coat and glass), m = 300
// (paint) or 2000 (glass), and L_env the sky radiance in direction r (the ground's,
// 0.15 * (ambient + sun * max(0, l_z)), for r below the horizon). footprint = world size of
// a pixel at the hit.
Vec3 SurfaceRadiance(const ShadingContext& context, const RayHit& hit, const Vec3& point, double footprint,
                     const Vec3& view);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_SHADING_H_
