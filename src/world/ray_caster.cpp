#include "src/world/ray_caster.h"

namespace zdepth {
namespace world {

RayHit CastRay(const ViewIndex& index, const std::vector<Primitive>& primitives, const Vec3& origin,
               const Vec3& direction, double x, double y, double depth_per_t, double t_max) {
  RayHit hit;
  double best = t_max;
  if (direction.z < 0.0 && origin.z > 0.0) {
    const double t = -origin.z / direction.z;
    if (t < best) {
      best = t;
      hit.primitive = kHitGround;
      hit.surface.t = t;
      hit.surface.normal = {0.0, 0.0, 1.0};
    }
  }
  const ViewIndex::Entry* begin;
  const ViewIndex::Entry* end;
  index.Candidates(x, y, &begin, &end);
  SurfaceHit s;
  for (const ViewIndex::Entry* e = begin; e != end; ++e) {
    if (e->min_depth > best * depth_per_t) break;
    if (Intersect(primitives[e->primitive], origin, direction, 1e-9, best, &s)) {
      best = s.t;
      hit.primitive = e->primitive;
      hit.surface = s;
    }
  }
  return hit;
}

}  // namespace world
}  // namespace zdepth
