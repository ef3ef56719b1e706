#ifndef ZDEPTH_SRC_KITTI_VELODYNE_H_
#define ZDEPTH_SRC_KITTI_VELODYNE_H_

// KITTI velodyne scans (velodyne_points/data/<frame>.bin): a flat array of float32
// records x, y, z, reflectance, little-endian, 16 bytes per point, no header. Coordinates
// in metres in the velodyne frame: x forward, y left, z up; reflectance in [0, 1].

#include <string>
#include <vector>

namespace zdepth::kitti {

struct VelodynePoint {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  float reflectance = 0.0f;
};

// Throws InputError (src/io/stereo_pair.h) naming the file if it is missing, unreadable,
// or its size is not a multiple of 16 bytes. An empty file is an empty scan. Values are
// returned as stored (NaN or inf included; the depth map drops such points).
std::vector<VelodynePoint> ReadVelodyneScan(const std::string& path);
// The same on bytes in memory; name is used in the messages.
std::vector<VelodynePoint> ParseVelodyneScan(const std::string& bytes, const std::string& name);

// Little-endian float32 records, whatever the host's byte order.
std::string VelodyneScanBytes(const std::vector<VelodynePoint>& points);
// Throws std::runtime_error naming the file if it cannot be written.
void WriteVelodyneScan(const std::string& path, const std::vector<VelodynePoint>& points);

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_VELODYNE_H_
