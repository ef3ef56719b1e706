#include "src/world/sun_shadow_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/world/ray_caster.h"

namespace zdepth {
namespace world {

SunShadowMap::SunShadowMap(const std::vector<Primitive>& primitives, const Vec3& to_sun, double texel,
                           double ground_margin, int max_side) {
  if (primitives.empty()) return;
  // View basis: depth along the sun's rays (downwards), e1 horizontal, e2 completing it.
  const Vec3 f = -Normalized(to_sun);
  Vec3 e1 = Normalized(Cross(f, {0.0, 0.0, 1.0}));
  const Vec3 e2 = Cross(f, e1);
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), 0.0};
  Vec3 hi{-lo.x, -lo.y, 0.0};
  for (const Primitive& p : primitives) {
    Vec3 c[8];
    BoundingCorners(p, c);
    for (const Vec3& q : c) {
      lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::max(lo.z, q.z)};
      hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
    }
  }
  lo.x -= ground_margin;
  lo.y -= ground_margin;
  hi.x += ground_margin;
  hi.y += ground_margin;
  const double top = hi.z + 1.0;
  double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300, d0 = 1e300;
  for (int i = 0; i < 8; ++i) {
    const Vec3 q{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? top : 0.0};
    a0 = std::min(a0, Dot(e1, q));
    a1 = std::max(a1, Dot(e1, q));
    b0 = std::min(b0, Dot(e2, q));
    b1 = std::max(b1, Dot(e2, q));
    d0 = std::min(d0, Dot(f, q));
  }
  texel = std::max({texel, (a1 - a0) / max_side, (b1 - b0) / max_side});
  view_.orthographic = true;
  view_.origin = a0 * e1 + b0 * e2 + (d0 - 1.0) * f;
  for (int j = 0; j < 3; ++j) {
    view_.R.m[0][j] = (&e1.x)[j];
    view_.R.m[1][j] = (&e2.x)[j];
    view_.R.m[2][j] = (&f.x)[j];
  }
  view_.fx = view_.fy = 1.0 / texel;
  view_.cx = view_.cy = -0.5;
  view_.width = static_cast<int>(std::ceil((a1 - a0) / texel)) + 1;
  view_.height = static_cast<int>(std::ceil((b1 - b0) / texel)) + 1;
  // A lit surface seen at a grazing sun angle changes depth by texel * cot(elevation) from one
  // texel to the next; the bias absorbs that for the filtered neighbours.
  const double sin_elevation = std::max(0.2, -f.z);
  bias_ = 0.08 + texel * (1.5 + 1.5 * std::sqrt(1.0 - sin_elevation * sin_elevation) / sin_elevation);

  const ViewIndex index(view_, primitives, 16);
  depth_.assign(static_cast<std::size_t>(view_.width) * view_.height, 0.0f);
  const double far = 1e4;
#pragma omp parallel for schedule(dynamic, 8)
  for (int y = 0; y < view_.height; ++y) {
    for (int x = 0; x < view_.width; ++x) {
      const Vec3 origin = view_.origin + ((x + 0.5) * texel) * e1 + ((y + 0.5) * texel) * e2;
      const RayHit hit = CastRay(index, primitives, origin, f, x, y, 1.0, far);
      depth_[static_cast<std::size_t>(y) * view_.width + x] =
          static_cast<float>(hit.primitive == kHitNothing ? far : hit.surface.t);
    }
  }
}

double SunShadowMap::Visibility(const Vec3& p) const {
  if (depth_.empty()) return 1.0;
  const Vec3 q = view_.R * (p - view_.origin);
  const double x = q.x * view_.fx - 0.5, y = q.y * view_.fy - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  if (x0 < 0 || y0 < 0 || x0 + 1 >= view_.width || y0 + 1 >= view_.height) return 1.0;
  const double ax = x - fx, ay = y - fy;
  auto lit = [&](int xx, int yy) {
    return q.z <= depth_[static_cast<std::size_t>(yy) * view_.width + xx] + bias_ ? 1.0 : 0.0;
  };
  const double top = lit(x0, y0) + ax * (lit(x0 + 1, y0) - lit(x0, y0));
  const double bottom = lit(x0, y0 + 1) + ax * (lit(x0 + 1, y0 + 1) - lit(x0, y0 + 1));
  return top + ay * (bottom - top);
}

}  // namespace world
}  // namespace zdepth
