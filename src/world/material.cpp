#include "src/world/material.h"

#include <cmath>

#include "src/world/hash_noise.h"
#include "src/world/texture_library.h"

namespace zdepth {
namespace world {
namespace {

Vec3 Scale(const Vec3& c, double s) { return {c.x * s, c.y * s, c.z * s}; }
Vec3 Mix(const Vec3& a, const Vec3& b, double w) { return a + w * (b - a); }

// Fraction of a pixel of width footprint centred at x that a periodic line of the given
// width (period 1) covers: a box-filtered square wave, so thin mortar and slab joints
// blend into their mean at a distance instead of flickering.
double LineCoverage(double x, double width, double footprint) {
  const double w = std::fmax(footprint, 1e-6);
  // Integral of the indicator of [0, width) mod 1 over [x - w/2, x + w/2], divided by w.
  auto integral = [width](double t) {
    const double f = std::floor(t);
    return f * width + std::fmin(t - f, width);
  };
  return std::fmin(1.0, (integral(x + 0.5 * w) - integral(x - 0.5 * w)) / w);
}

Vec3 Brick(const Surface& s, double u, double v, double fp) {
  constexpr double kW = 0.24, kH = 0.075, kMortar = 0.012;
  const double row = std::floor(v / kH);
  const double uu = u + (static_cast<long>(row) % 2 != 0 ? 0.5 * kW : 0.0);
  const double col = std::floor(uu / kW);
  const double shade = 0.8 + 0.35 * ToUnit(Hash(s.seed, static_cast<std::uint64_t>(row * 7919 + col)));
  const double grain = 0.08 * FractalNoise(u, v, 20.0, 2, fp, s.seed + 11);
  const Vec3 brick = Scale(s.colour, shade + grain);
  const double mortar = std::fmax(LineCoverage(v / kH, kMortar / kH, fp / kH),
                                  LineCoverage(uu / kW, kMortar / kW, fp / kW));
  return Mix(brick, {0.62, 0.6, 0.56}, mortar);
}

// Window grid on façades: floors every 3.2 m, one window per 2.8 m, 1.3 x 1.6 m panes that
// are dark, near-uniform glass (a dark, textureless region).
bool InWindow(const Surface& s, double u, double v) {
  const double bay = 2.6 + 0.8 * ToUnit(Hash(s.seed, 101));
  const double floor_h = 3.0 + 0.5 * ToUnit(Hash(s.seed, 102));
  if (v < 1.0) return false;
  const double fu = std::fmod(u, bay) / bay, fv = std::fmod(v - 1.0, floor_h) / floor_h;
  const bool shop = v < floor_h && ToUnit(Hash(s.seed, 103)) < 0.4;  // ground-floor shop front
  if (shop) return fu > 0.08 && fu < 0.92 && v > 0.4 && v < floor_h - 0.3;
  return fu > 0.25 && fu < 0.75 && fv > 0.3 && fv < 0.82;
}

}  // namespace

Vec3 Albedo(const Surface& s, double u, double v, const Vec3& n, double fp,
            const TextureLibrary* photos) {
  if (s.windows && std::fabs(n.z) < 0.5 && InWindow(s, u, v)) {
    const double g = 0.05 + 0.03 * FractalNoise(u, v, 0.7, 2, fp, s.seed + 5);
    return {g, g * 1.05, g * 1.15};
  }
  switch (s.material) {
    case Material::kAsphalt: {
      const double g = 1.0 + 0.22 * FractalNoise(u, v, 3.0, 6, fp, s.seed) +
                       0.12 * FractalNoise(u, v, 0.15, 2, fp, s.seed + 1);
      return Scale(s.colour, g);
    }
    case Material::kPaving: {
      const double joint = std::fmax(LineCoverage(u / 0.5, 0.03, fp / 0.5),
                                     LineCoverage(v / 0.5, 0.03, fp / 0.5));
      const double slab = 0.9 + 0.2 * ToUnit(Hash(s.seed, static_cast<std::uint64_t>(
                                                              std::floor(u / 0.5) * 4099 + std::floor(v / 0.5))));
      const Vec3 c = Scale(s.colour, slab + 0.1 * FractalNoise(u, v, 6.0, 3, fp, s.seed));
      return Mix(c, Scale(s.colour, 0.45), joint);
    }
    case Material::kGrass: {
      const double g = 1.0 + 0.35 * FractalNoise(u, v, 2.0, 6, fp, s.seed);
      return Mix(Scale(s.colour, g), {0.35, 0.3, 0.2}, 0.5 + 0.5 * FractalNoise(u, v, 0.2, 2, fp, s.seed + 3));
    }
    case Material::kBrick: return Brick(s, u, v, fp);
    case Material::kPlaster: return Scale(s.colour, 1.0 + 0.03 * FractalNoise(u, v, 0.3, 2, fp, s.seed));
    case Material::kConcrete:
      return Scale(s.colour, 1.0 + 0.25 * FractalNoise(u, v, 1.5, 6, fp, s.seed));
    case Material::kFoliage: {
      const double a = FractalNoise(u, v, 5.0, 4, fp, s.seed);
      return Scale(s.colour, 0.75 + 0.6 * a);
    }
    case Material::kBark: return Scale(s.colour, 0.9 + 0.3 * FractalNoise(4.0 * u, 0.5 * v, 6.0, 3, fp, s.seed));
    case Material::kCarPaint:
    case Material::kGlass:
    case Material::kMetal:
    case Material::kLaneMark: return s.colour;
    case Material::kPhoto:
      if (photos != nullptr && s.photo >= 0 && s.photo < photos->size()) {
        const Vec3 p = photos->Sample(s.photo, u, v, fp);
        return {p.x * s.colour.x / 0.6, p.y * s.colour.y / 0.6, p.z * s.colour.z / 0.6};
      }
      return s.colour;
  }
  return s.colour;
}

double Reflectance(const Surface& s) { return (s.colour.x + s.colour.y + s.colour.z) / 3.0; }

}  // namespace world
}  // namespace zdepth
