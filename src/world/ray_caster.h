#ifndef ZDEPTH_SRC_WORLD_RAY_CASTER_H_
#define ZDEPTH_SRC_WORLD_RAY_CASTER_H_

// Exact nearest-hit ray casting against the ground plane z = 0 and the primitives of a
// ViewIndex. Occlusion is exact: the nearest analytic intersection wins.

#include <vector>

#include "src/world/primitive.h"
#include "src/world/view_index.h"

namespace zdepth {
namespace world {

constexpr int kHitGround = -1;
constexpr int kHitNothing = -2;

struct RayHit {
  int primitive = kHitNothing;  // index into the primitives, kHitGround or kHitNothing
  SurfaceHit surface;           // t, normal and surface coordinates (ground: normal +z)
};

// Casts origin + t * direction, t in (0, t_max). (x, y) is the ray's image position in the
// index's view (it picks the tile); depth_per_t converts t to that view's depth (1 for a
// camera ray whose direction has view depth 1).
RayHit CastRay(const ViewIndex& index, const std::vector<Primitive>& primitives, const Vec3& origin,
               const Vec3& direction, double x, double y, double depth_per_t, double t_max);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_RAY_CASTER_H_
