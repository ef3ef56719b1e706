#include "src/world/primitive.h"

#include <cmath>
#include <utility>

namespace zdepth {
namespace world {
namespace {

bool IntersectBox(const Primitive& p, const Vec3& o, const Vec3& d, double t_min, double t_max,
                  SurfaceHit* hit) {
  const double c = p.cos_yaw, s = p.sin_yaw;
  const Vec3 q = o - p.centre;
  // Ray in the box frame (rotate by -yaw about z).
  const double ol[3] = {c * q.x + s * q.y, -s * q.x + c * q.y, q.z};
  const double dl[3] = {c * d.x + s * d.y, -s * d.x + c * d.y, d.z};
  const double h[3] = {p.half.x, p.half.y, p.half.z};
  double t0 = t_min, t1 = t_max;
  int axis = -1;
  double sign = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(dl[a]) < 1e-15) {
      if (ol[a] < -h[a] || ol[a] > h[a]) return false;
      continue;
    }
    const double inv = 1.0 / dl[a];
    double ta = (-h[a] - ol[a]) * inv, tb = (h[a] - ol[a]) * inv;
    double sa = -1.0;
    if (ta > tb) {
      std::swap(ta, tb);
      sa = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = a;
      sign = sa;
    }
    if (tb < t1) t1 = tb;
    if (t0 > t1) return false;
  }
  if (axis < 0) return false;  // origin inside the box: not a visible surface
  const double lx = ol[0] + t0 * dl[0], ly = ol[1] + t0 * dl[1], lz = ol[2] + t0 * dl[2];
  double nl[3] = {0.0, 0.0, 0.0};
  nl[axis] = sign;
  hit->t = t0;
  hit->normal = {c * nl[0] - s * nl[1], s * nl[0] + c * nl[1], nl[2]};
  // Face coordinates: the horizontal coordinate along the face, and height from the bottom.
  if (axis == 0) {
    hit->u = ly + h[1];
    hit->v = lz + h[2];
  } else if (axis == 1) {
    hit->u = lx + h[0];
    hit->v = lz + h[2];
  } else {
    hit->u = lx + h[0];
    hit->v = ly + h[1];
  }
  return true;
}

bool IntersectCylinder(const Primitive& p, const Vec3& o, const Vec3& d, double t_min,
                       double t_max, SurfaceHit* hit) {
  const double r = p.half.x;
  const double qx = o.x - p.centre.x, qy = o.y - p.centre.y;
  const double a = d.x * d.x + d.y * d.y;
  double best = t_max;
  bool found = false;
  if (a > 1e-18) {
    const double b = qx * d.x + qy * d.y;
    const double c = qx * qx + qy * qy - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o.z + t * d.z - p.centre.z;
      if (t > t_min && t < best && std::fabs(z) <= p.half.z) {
        best = t;
        found = true;
        const double nx = (qx + t * d.x) / r, ny = (qy + t * d.y) / r;
        hit->normal = {nx, ny, 0.0};
        hit->u = r * std::atan2(ny, nx);
        hit->v = z + p.half.z;
      }
    }
  }
  // Top cap (the bottom one stands on the ground or is hidden inside another shape).
  if (std::fabs(d.z) > 1e-15) {
    const double t = (p.centre.z + p.half.z - o.z) / d.z;
    if (t > t_min && t < best) {
      const double x = qx + t * d.x, y = qy + t * d.y;
      if (x * x + y * y <= r * r) {
        best = t;
        found = true;
        hit->normal = {0.0, 0.0, 1.0};
        hit->u = x;
        hit->v = y;
      }
    }
  }
  if (found) hit->t = best;
  return found;
}

bool IntersectSphere(const Primitive& p, const Vec3& o, const Vec3& d, double t_min, double t_max,
                     SurfaceHit* hit) {
  const Vec3 q = o - p.centre;
  const double r = p.half.x;
  const double a = Dot(d, d), b = Dot(q, d), c = Dot(q, q) - r * r;
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t <= t_min || t >= t_max) return false;
  const Vec3 n = (1.0 / r) * (q + t * d);
  hit->t = t;
  hit->normal = n;
  hit->u = r * std::atan2(n.y, n.x);
  hit->v = r * std::acos(std::fmax(-1.0, std::fmin(1.0, n.z)));
  return true;
}

}  // namespace

bool Intersect(const Primitive& p, const Vec3& origin, const Vec3& direction, double t_min,
               double t_max, SurfaceHit* hit) {
  switch (p.shape) {
    case Shape::kBox: return IntersectBox(p, origin, direction, t_min, t_max, hit);
    case Shape::kCylinder: return IntersectCylinder(p, origin, direction, t_min, t_max, hit);
    case Shape::kSphere: return IntersectSphere(p, origin, direction, t_min, t_max, hit);
  }
  return false;
}

void BoundingCorners(const Primitive& p, Vec3 corners[8]) {
  double hx = p.half.x, hy = p.half.y, yaw = p.yaw;
  if (p.shape != Shape::kBox) {
    hy = hx;
    yaw = 0.0;
  }
  const double hz = p.shape == Shape::kSphere ? hx : p.half.z;
  const double c = std::cos(yaw), s = std::sin(yaw);
  int k = 0;
  for (int i = -1; i <= 1; i += 2)
    for (int j = -1; j <= 1; j += 2)
      for (int l = -1; l <= 1; l += 2) {
        const double lx = i * hx, ly = j * hy;
        corners[k++] = {p.centre.x + c * lx - s * ly, p.centre.y + s * lx + c * ly, p.centre.z + l * hz};
      }
}

}  // namespace world
}  // namespace zdepth
