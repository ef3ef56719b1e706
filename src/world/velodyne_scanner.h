#ifndef ZDEPTH_SRC_WORLD_VELODYNE_SCANNER_H_
#define ZDEPTH_SRC_WORLD_VELODYNE_SCANNER_H_

// A simulated 64-beam spinning lidar in the manner of KITTI's Velodyne HDL-64E: beam
// elevations from +2 to -8.33 degrees (32 beams, 1/3 degree apart) and -8.83 to -24.9
// degrees (32 beams, about 1/2 degree apart), one firing per azimuth step over 360 degrees,
// returns up to max_range with Gaussian range noise. The scan is instantaneous (no motion
// during the sweep). Points are in the velodyne frame (x forward, y left, z up).

#include <cstdint>
#include <vector>

#include "src/world/primitive.h"
#include "src/world/street_scene.h"
#include "src/world/vec3.h"

namespace zdepth {
namespace world {

struct VelodyneSettings {
  double azimuth_step_deg = 0.09;
  double max_range = 120.0;
  double min_range = 1.0;
  double range_noise = 0.01;  // standard deviation, metres
};

// The 64 beam elevations in degrees, highest first.
std::vector<double> VelodyneElevations();

// x, y, z, reflectance per return (4 floats each), in the velodyne frame.
std::vector<float> ScanVelodyne(const StreetScene& scene, const std::vector<Primitive>& primitives,
                                const Rigid& world_from_velo, const VelodyneSettings& settings,
                                std::uint64_t noise_seed);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_VELODYNE_SCANNER_H_
