#include "src/world/street.h"

#include <cmath>

namespace zdepth {
namespace world {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

double Street::Offset(double x) const {
  return amplitude[0] * std::sin(kTwoPi * x / wavelength[0] + phase[0]) +
         amplitude[1] * std::sin(kTwoPi * x / wavelength[1] + phase[1]);
}

double Street::Slope(double x) const {
  return amplitude[0] * kTwoPi / wavelength[0] * std::cos(kTwoPi * x / wavelength[0] + phase[0]) +
         amplitude[1] * kTwoPi / wavelength[1] * std::cos(kTwoPi * x / wavelength[1] + phase[1]);
}

Vec3 Street::ToWorld(double s, double l, double z) const {
  const double h = Heading(s);
  return {s - l * std::sin(h), Offset(s) + l * std::cos(h), z};
}

double Street::Lateral(double x, double y) const {
  const double g = Slope(x);
  return (y - Offset(x)) / std::sqrt(1.0 + g * g);
}

Surface Street::GroundSurface(double x, double y, double footprint, double* u, double* v,
                              double* paint) const {
  const double l = Lateral(x, y);
  const double al = std::fabs(l);
  *u = x;
  *v = l;
  *paint = 0.0;
  if (al < road_half_width) {
    // Dashed centre line (3 m dash, 6 m gap) and solid edge lines, 0.12 m wide; box-filtered
    // by the footprint so that they fade rather than alias with distance.
    const double w = 0.12, fp = std::fmax(footprint, 1e-4);
    auto cover = [fp, w](double d) { return std::fmax(0.0, std::fmin(1.0, (0.5 * (w + fp) - d) / fp)); };
    if (std::fmod(std::fabs(x), 9.0) < 3.0) *paint = cover(al);
    *paint = std::fmax(*paint, cover(std::fabs(al - (road_half_width - 0.3))));
    return asphalt;
  }
  for (const SideStreet& side : side_streets) {
    if (side.side * l > 0.0 && std::fabs(x - side.s) < side.half_width) return asphalt;
    if (side.side * l > 0.0 && std::fabs(x - side.s) < side.half_width + sidewalk_width) return paving;
  }
  if (al < road_half_width + sidewalk_width) return paving;
  return grass;
}

}  // namespace world
}  // namespace zdepth
