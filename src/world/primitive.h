#ifndef ZDEPTH_SRC_WORLD_PRIMITIVE_H_
#define ZDEPTH_SRC_WORLD_PRIMITIVE_H_

// The analytic shapes the synthetic street is built from, and their exact ray
// intersections: boxes rotated about the vertical (buildings, cars, lamp arms), vertical
// cylinders (poles, trunks) and spheres (tree crowns). World frame: x, y horizontal,
// z up, ground at z = 0.

#include <cmath>
#include <cstdint>

#include "src/world/material.h"
#include "src/world/vec3.h"

namespace zdepth {
namespace world {

enum class Shape : std::uint8_t { kBox, kCylinder, kSphere };

struct Primitive {
  Shape shape = Shape::kBox;
  // Box: centre; cylinder: centre of its axis; sphere: centre.
  Vec3 centre;
  // Rotation about z (box only): local x is world (cos yaw, sin yaw, 0). Set with SetYaw,
  // which caches the cosine and sine for the intersection loop.
  double yaw = 0.0;
  double cos_yaw = 1.0, sin_yaw = 0.0;
  // Box: half extents along local x, y, z; cylinder: radius = half.x, half height = half.z;
  // sphere: radius = half.x.
  Vec3 half;
  Surface surface;
};

// What a ray hits: the ray parameter t (point = origin + t * direction), the outward unit
// normal in the world frame, and 2D surface coordinates in metres for texturing (boxes:
// the face's horizontal coordinate and height; cylinders: arc length and height).
struct SurfaceHit {
  double t = 0.0;
  Vec3 normal;
  double u = 0.0, v = 0.0;
};

inline void SetYaw(Primitive* p, double yaw) {
  p->yaw = yaw;
  p->cos_yaw = std::cos(yaw);
  p->sin_yaw = std::sin(yaw);
}

// Nearest intersection with t in (t_min, t_max); false if none. direction need not be unit.
bool Intersect(const Primitive& p, const Vec3& origin, const Vec3& direction, double t_min,
               double t_max, SurfaceHit* hit);

// The 8 corners of a box bounding p (for screen-space binning).
void BoundingCorners(const Primitive& p, Vec3 corners[8]);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_PRIMITIVE_H_
