#ifndef ZDEPTH_SRC_WORLD_WORLD_README_H_
#define ZDEPTH_SRC_WORLD_WORLD_README_H_

// The generated DIR/README.md of a synthetic world: camera, scene statistics per drive,
// seed and the command. It holds no timing or path, so it is byte-identical for equal
// options like every other file.

#include <string>
#include <vector>

#include "src/kitti/calibration.h"
#include "src/world/photometric_camera.h"
#include "src/world/street_scene.h"

namespace zdepth {
namespace world {

struct WorldOptions;
struct WorldSummary;

struct DriveStatistics {
  std::string name;
  bool test = false;
  int buildings = 0, side_streets = 0, trees = 0, poles = 0, parked_cars = 0, moving_cars = 0;
  double step = 0.0, road_half_width = 0.0, sun_elevation_deg = 0.0, sun_azimuth_deg = 0.0;
  double sun = 0.0, ambient = 0.0;
  CameraResponse right;
};

DriveStatistics DescribeDrive(const StreetScene& scene, const std::string& name, bool test,
                              const CameraResponse& right);

// Throws std::runtime_error naming the file if it cannot be written.
void WriteWorldReadme(const std::string& path, const WorldOptions& options, const std::string& command,
                      const kitti::CamToCamCalibration& cam_to_cam, double focal, double baseline,
                      const std::vector<DriveStatistics>& drives, const WorldSummary& summary,
                      const std::vector<std::string>& photos);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_WORLD_README_H_
