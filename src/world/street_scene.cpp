#include "src/world/street_scene.h"

#include <algorithm>
#include <cmath>

#include "src/world/hash_noise.h"
#include "src/world/kitti_rig.h"

namespace zdepth {
namespace world {
namespace {

constexpr double kPi = 3.141592653589793;

Primitive Box(const Street& street, double s, double l, double z, double length, double width,
              double height, const Surface& surface) {
  Primitive p;
  p.shape = Shape::kBox;
  p.centre = street.ToWorld(s, l, z);
  SetYaw(&p, street.Heading(s));
  p.half = {0.5 * length, 0.5 * width, 0.5 * height};
  p.surface = surface;
  return p;
}

Surface Make(Material m, Vec3 colour, std::uint32_t seed, bool windows = false) {
  Surface s;
  s.material = m;
  s.colour = colour;
  s.seed = seed;
  s.windows = windows;
  return s;
}

Vec3 Jitter(DrawStream& r, Vec3 c, double amount) {
  auto j = [&](double v) { return std::fmin(0.95, std::fmax(0.02, v * (1.0 + r.Uniform(-amount, amount)))); };
  return {j(c.x), j(c.y), j(c.z)};
}

Surface FacadeSurface(DrawStream& r, int photos) {
  const std::uint32_t seed = static_cast<std::uint32_t>(r.Uniform() * 4294967295.0);
  const double pick = r.Uniform();
  const bool windows = r.Chance(0.8);
  if (photos > 0 && pick < 0.15) {
    Surface s = Make(Material::kPhoto, {0.6, 0.6, 0.6}, seed, windows);
    s.photo = r.Index(photos);
    return s;
  }
  if (pick < 0.45) return Make(Material::kBrick, Jitter(r, {0.55, 0.27, 0.18}, 0.25), seed, windows);
  if (pick < 0.72) {
    // Plain plaster, light or dark: the textureless façades.
    const Vec3 base = r.Chance(0.25) ? Vec3{0.12, 0.12, 0.13} : Vec3{0.75, 0.72, 0.64};
    return Make(Material::kPlaster, Jitter(r, base, 0.2), seed, windows);
  }
  return Make(Material::kConcrete, Jitter(r, {0.5, 0.5, 0.48}, 0.2), seed, windows);
}

std::vector<Primitive> CarParts(DrawStream& r, double length) {
  const Vec3 paints[6] = {{0.7, 0.05, 0.05}, {0.8, 0.8, 0.8}, {0.05, 0.05, 0.06},
                          {0.1, 0.2, 0.5},   {0.5, 0.5, 0.52}, {0.75, 0.65, 0.2}};
  const Surface paint = Make(Material::kCarPaint, Jitter(r, paints[r.Index(6)], 0.1), 0);
  const Surface glass = Make(Material::kGlass, {0.06, 0.07, 0.08}, 0);
  const Surface under = Make(Material::kGlass, {0.03, 0.03, 0.03}, 0);
  const double width = r.Uniform(1.65, 1.85), body_top = r.Uniform(0.95, 1.1);
  std::vector<Primitive> parts(3);
  parts[0].half = {0.5 * length, 0.5 * width, 0.5 * (body_top - 0.3)};
  parts[0].centre = {0.0, 0.0, 0.5 * (body_top + 0.3)};
  parts[0].surface = paint;
  const double cabin = length * r.Uniform(0.45, 0.6), cabin_h = r.Uniform(0.4, 0.55);
  parts[1].half = {0.5 * cabin, 0.5 * width - 0.1, 0.5 * cabin_h};
  parts[1].centre = {-0.05 * length, 0.0, body_top + 0.5 * cabin_h};
  parts[1].surface = glass;
  parts[2].half = {0.5 * length - 0.3, 0.5 * width - 0.1, 0.12};
  parts[2].centre = {0.0, 0.0, 0.18};
  parts[2].surface = under;
  return parts;
}

// Car parts placed at street coordinate (s, l), facing along the street (flip: backwards).
void PlaceCar(const Street& street, const std::vector<Primitive>& parts, double s, double l, bool flip,
              std::vector<Primitive>* out) {
  const double heading = street.Heading(s) + (flip ? kPi : 0.0);
  const Mat3 rot = RotationZ(heading);
  const Vec3 base = street.ToWorld(s, l, 0.0);
  for (Primitive p : parts) {
    p.centre = base + rot * p.centre;
    SetYaw(&p, heading);
    out->push_back(p);
  }
}

void Tree(DrawStream& r, const Street& street, double s, double l, std::vector<Primitive>* out) {
  const double trunk_h = r.Uniform(2.0, 3.5), radius = r.Uniform(0.1, 0.22);
  Primitive trunk;
  trunk.shape = Shape::kCylinder;
  trunk.centre = street.ToWorld(s, l, 0.5 * trunk_h);
  trunk.half = {radius, radius, 0.5 * trunk_h};
  trunk.surface = Make(Material::kBark, Jitter(r, {0.3, 0.22, 0.15}, 0.2),
                       static_cast<std::uint32_t>(r.Uniform() * 1e9));
  out->push_back(trunk);
  Primitive crown;
  crown.shape = Shape::kSphere;
  const double cr = r.Uniform(1.2, 2.6);
  crown.centre = street.ToWorld(s, l, trunk_h + 0.7 * cr);
  crown.half = {cr, cr, cr};
  crown.surface = Make(Material::kFoliage, Jitter(r, {0.16, 0.32, 0.1}, 0.3),
                       static_cast<std::uint32_t>(r.Uniform() * 1e9));
  out->push_back(crown);
}

void LampPost(DrawStream& r, const Street& street, double s, double side, double kerb,
              std::vector<Primitive>* out) {
  const double h = r.Uniform(5.5, 8.0);
  const Surface metal = Make(Material::kMetal, Jitter(r, {0.35, 0.36, 0.38}, 0.2), 0);
  Primitive pole;
  pole.shape = Shape::kCylinder;
  pole.centre = street.ToWorld(s, side * (kerb + 0.5), 0.5 * h);
  pole.half = {0.085, 0.085, 0.5 * h};
  pole.surface = metal;
  out->push_back(pole);
  const double arm = r.Uniform(1.2, 2.2);
  Primitive a = Box(street, s, side * (kerb + 0.5 - 0.5 * arm), h - 0.1, 0.14, arm, 0.14, metal);
  out->push_back(a);
}

void SignPost(DrawStream& r, const Street& street, double s, double side, double kerb,
              std::vector<Primitive>* out) {
  const Surface metal = Make(Material::kMetal, {0.45, 0.45, 0.46}, 0);
  Primitive pole;
  pole.shape = Shape::kCylinder;
  pole.centre = street.ToWorld(s, side * (kerb + 0.35), 1.3);
  pole.half = {0.035, 0.035, 1.3};
  pole.surface = metal;
  out->push_back(pole);
  const Vec3 colours[3] = {{0.1, 0.25, 0.6}, {0.75, 0.1, 0.1}, {0.85, 0.85, 0.85}};
  out->push_back(Box(street, s - 0.06, side * (kerb + 0.35), 2.3, 0.04, 0.6, 0.6,
                     Make(Material::kPlaster, colours[r.Index(3)], 0)));
}

}  // namespace

StreetScene GenerateStreetScene(std::uint64_t seed, int drive, const SceneOptions& options) {
  StreetScene scene;
  scene.seed = Hash(seed, 0x5C3E2Eull, static_cast<std::uint64_t>(drive));
  DrawStream r(scene.seed);
  scene.frames = options.frames;
  scene.step = r.Uniform(0.85, 1.15);
  scene.start_s = 0.0;

  Street& st = scene.street;
  st.amplitude[0] = r.Uniform(2.0, 7.0);
  st.wavelength[0] = r.Uniform(280.0, 420.0);
  st.amplitude[1] = r.Uniform(0.0, 3.0);
  st.wavelength[1] = r.Uniform(150.0, 250.0);
  st.phase[0] = r.Uniform(0.0, 2.0 * kPi);
  st.phase[1] = r.Uniform(0.0, 2.0 * kPi);
  // Two 3.5 m lanes plus a parking strip: the ego lane (l = -1.75) stays clear of parked cars.
  st.road_half_width = r.Uniform(5.4, 7.0);
  st.sidewalk_width = r.Uniform(1.8, 4.0);
  st.lane_offset = 1.75;
  scene.ego_lateral = -st.lane_offset;
  st.asphalt = Make(Material::kAsphalt, Jitter(r, {0.2, 0.2, 0.21}, 0.15), static_cast<std::uint32_t>(r.Uniform() * 1e9));
  st.paving = Make(Material::kPaving, Jitter(r, {0.5, 0.48, 0.45}, 0.15), static_cast<std::uint32_t>(r.Uniform() * 1e9));
  st.grass = Make(Material::kGrass, Jitter(r, {0.25, 0.4, 0.15}, 0.2), static_cast<std::uint32_t>(r.Uniform() * 1e9));
  st.lane_mark = Make(Material::kLaneMark, {0.85, 0.85, 0.82}, 0);

  const double s_lo = scene.start_s - 40.0;
  const double s_hi = scene.start_s + scene.step * options.frames + 240.0;
  const double kerb = st.road_half_width;
  const double facade_base = kerb + st.sidewalk_width + r.Uniform(0.0, 3.0);
  std::vector<Primitive>& out = scene.statics;

  for (int side = -1; side <= 1; side += 2) {
    double s = s_lo;
    while (s < s_hi) {
      const double pick = r.Uniform();
      if (pick < 0.07) {  // side street
        const double half = r.Uniform(4.0, 6.0);
        st.side_streets.push_back({s + st.sidewalk_width + half, half, side});
        s += 2.0 * (half + st.sidewalk_width) + 1.0;
      } else if (pick < 0.22) {  // gap: an empty lot, sometimes with trees
        const double len = r.Uniform(4.0, 16.0);
        if (len > 7.0 && r.Chance(0.6)) {
          Tree(r, st, s + 0.5 * len, side * (facade_base + r.Uniform(1.0, 4.0)), &out);
          ++scene.trees;
        }
        s += len;
      } else {  // building
        const double len = r.Uniform(8.0, 30.0), depth = r.Uniform(8.0, 16.0);
        const double height = r.Uniform(5.0, 22.0), setback = r.Chance(0.5) ? 0.0 : r.Uniform(0.5, 5.0);
        const double front = facade_base + setback;
        out.push_back(Box(st, s + 0.5 * len, side * (front + 0.5 * depth), 0.5 * height, len, depth, height,
                          FacadeSurface(r, options.photos)));
        ++scene.buildings;
        s += len + (r.Chance(0.3) ? r.Uniform(0.5, 3.0) : 0.0);
      }
    }
    // Kerb-side furniture: lamp posts, sign posts, trees and parked cars, avoiding side streets.
    auto in_side_street = [&](double x, double margin) {
      for (const SideStreet& ss : st.side_streets)
        if (ss.side == side && std::fabs(x - ss.s) < ss.half_width + st.sidewalk_width + margin) return true;
      return false;
    };
    for (s = s_lo + r.Uniform(0.0, 20.0); s < s_hi; s += r.Uniform(18.0, 32.0)) {
      if (in_side_street(s, 0.5)) continue;
      LampPost(r, st, s, side, kerb, &out);
      ++scene.poles;
    }
    for (s = s_lo + r.Uniform(0.0, 30.0); s < s_hi; s += r.Uniform(25.0, 60.0)) {
      if (in_side_street(s, 0.5)) continue;
      SignPost(r, st, s, side, kerb, &out);
      ++scene.poles;
    }
    for (s = s_lo + r.Uniform(0.0, 10.0); s < s_hi; s += r.Uniform(9.0, 22.0)) {
      if (in_side_street(s, 2.0) || !r.Chance(0.55)) continue;
      Tree(r, st, s, side * (kerb + 0.65 * st.sidewalk_width), &out);
      ++scene.trees;
    }
    for (s = s_lo; s < s_hi; s += 6.0) {
      if (in_side_street(s, 3.0) || !r.Chance(0.45)) continue;
      const std::vector<Primitive> parts = CarParts(r, r.Uniform(3.8, 4.8));
      PlaceCar(st, parts, s + r.Uniform(-0.4, 0.4), side * (kerb - 1.05), side > 0 && r.Chance(0.7), &out);
      ++scene.parked_cars;
    }
  }
  std::sort(out.begin(), out.end(), [](const Primitive& a, const Primitive& b) { return a.centre.x < b.centre.x; });

  // Moving cars: ahead of the car in its lane (never slower, so never reached) and oncoming.
  const int movers = 3 + r.Index(4);
  for (int i = 0; i < movers; ++i) {
    MovingCar car;
    const bool oncoming = r.Chance(0.6);
    car.lateral = oncoming ? st.lane_offset : -st.lane_offset;
    car.speed = oncoming ? -r.Uniform(0.6, 1.6) : scene.step + r.Uniform(0.0, 0.4);
    car.s0 = oncoming ? scene.start_s + r.Uniform(20.0, scene.step * options.frames + 150.0)
                      : scene.start_s + r.Uniform(12.0, 60.0);
    car.parts = CarParts(r, r.Uniform(3.8, 4.8));
    scene.movers.push_back(car);
  }

  Lighting& L = scene.light;
  const double azimuth = r.Uniform(0.0, 2.0 * kPi), elevation = r.Uniform(20.0, 60.0) * kPi / 180.0;
  L.to_sun = {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
  const bool overcast = r.Chance(0.2);
  const double sun = overcast ? 0.15 : r.Uniform(0.8, 1.1);
  L.sun = {sun * 1.0, sun * 0.96, sun * 0.88};
  const double sky = overcast ? 0.75 : r.Uniform(0.3, 0.45);
  L.ambient = {sky * 0.9, sky * 0.95, sky * 1.1};
  L.sky_horizon = overcast ? Vec3{0.8, 0.8, 0.82} : Vec3{0.78, 0.84, 0.92};
  L.sky_zenith = overcast ? Vec3{0.65, 0.66, 0.7} : Vec3{0.3, 0.45, 0.8};
  L.cloud_seed = Hash(scene.seed, 77);
  L.cloud_cover = overcast ? 0.2 : r.Uniform(0.0, 0.6);

  scene.exposure_amplitude = r.Uniform(0.05, 0.3);
  scene.exposure_period = r.Uniform(30.0, 90.0);
  scene.exposure_phase = r.Uniform(0.0, 2.0 * kPi);
  scene.exposure_jitter = 0.03;
  return scene;
}

Rigid VelodynePose(const StreetScene& scene, int frame) {
  const double s = scene.start_s + scene.step * frame;
  Rigid pose;
  pose.R = RotationZ(scene.street.Heading(s));
  pose.t = scene.street.ToWorld(s, scene.ego_lateral, kVelodyneHeight);
  return pose;
}

double ExposureGain(const StreetScene& scene, int frame) {
  const double jitter = scene.exposure_jitter * ToGaussian(Hash(scene.seed, 0xE1ull, static_cast<std::uint64_t>(frame)));
  return std::exp(scene.exposure_amplitude * std::sin(6.283185307179586 * frame / scene.exposure_period +
                                                      scene.exposure_phase) + jitter);
}

std::vector<Primitive> FramePrimitives(const StreetScene& scene, int frame, double s_min, double s_max,
                                       std::size_t* first_moving) {
  std::vector<Primitive> out;
  const auto lo = std::lower_bound(scene.statics.begin(), scene.statics.end(), s_min - 40.0,
                                   [](const Primitive& p, double x) { return p.centre.x < x; });
  for (auto it = lo; it != scene.statics.end() && it->centre.x <= s_max + 40.0; ++it) out.push_back(*it);
  *first_moving = out.size();
  for (const MovingCar& car : scene.movers) {
    const double s = car.s0 + car.speed * frame;
    if (s < s_min - 10.0 || s > s_max + 10.0) continue;
    PlaceCar(scene.street, car.parts, s, car.lateral, car.speed < 0.0, &out);
  }
  return out;
}

}  // namespace world
}  // namespace zdepth
