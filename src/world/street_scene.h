#ifndef ZDEPTH_SRC_WORLD_STREET_SCENE_H_
#define ZDEPTH_SRC_WORLD_STREET_SCENE_H_

// One drive's world: a procedurally generated street (façades on both sides at varying
// setbacks, with gaps and side streets; parked and moving cars; lamp posts, sign posts and
// trees), its lighting, and the car's trajectory along it. Everything is a pure function
// of (seed, drive index, options), drawn from counter-based streams (hash_noise.h).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "src/world/primitive.h"
#include "src/world/street.h"
#include "src/world/vec3.h"

namespace zdepth {
namespace world {

struct Lighting {
  Vec3 to_sun;       // unit vector towards the sun (world frame)
  Vec3 sun;          // sun irradiance per channel (on a surface facing it)
  Vec3 ambient;      // sky irradiance per channel (every surface)
  Vec3 sky_horizon;  // sky radiance at the horizon and at the zenith
  Vec3 sky_zenith;
  std::uint64_t cloud_seed = 0;
  double cloud_cover = 0.0;
};

// A car driving along a lane at constant speed: its parts in the car frame (x forward,
// y left, z up) are placed at street coordinate s(f) = s0 + speed * f, lateral l.
struct MovingCar {
  double s0 = 0.0;
  double speed = 0.0;  // m per frame, negative for oncoming traffic
  double lateral = 0.0;
  std::vector<Primitive> parts;
};

struct SceneOptions {
  int frames = 100;
  int photos = 0;  // photographs available for façades (TextureLibrary::size())
};

struct StreetScene {
  Street street;
  std::vector<Primitive> statics;  // sorted by centre.x
  std::vector<MovingCar> movers;
  Lighting light;
  double start_s = 0.0;
  double step = 1.0;  // metres per frame along the street
  double ego_lateral = -1.8;
  int frames = 0;
  // Exposure: log gain = a sin(2 pi f / period + phase) + jitter per frame.
  double exposure_amplitude = 0.0, exposure_period = 50.0, exposure_phase = 0.0;
  double exposure_jitter = 0.0;
  std::uint64_t seed = 0;  // the drive's stream (for per-frame draws)
  // Statistics for the generated README.
  int buildings = 0, trees = 0, poles = 0, parked_cars = 0;
};

StreetScene GenerateStreetScene(std::uint64_t seed, int drive, const SceneOptions& options);

// Pose of the velodyne frame (x forward, y left, z up) in the world at a frame.
Rigid VelodynePose(const StreetScene& scene, int frame);

// Exposure gain of a frame (the same for both cameras).
double ExposureGain(const StreetScene& scene, int frame);

// The static primitives whose centre lies in [s_min, s_max] (plus a margin of 40 m for long
// façades), then the moving cars' parts at the frame from index *first_moving on.
std::vector<Primitive> FramePrimitives(const StreetScene& scene, int frame, double s_min,
                                       double s_max, std::size_t* first_moving);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_STREET_SCENE_H_
