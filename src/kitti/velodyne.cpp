#include "src/kitti/velodyne.h"

#include "src/io/stereo_pair.h"
#include "src/io/file_bytes.h"
#include "src/kitti/little_endian.h"

namespace zdepth::kitti {

constexpr std::size_t kPointBytes = 16;

std::vector<VelodynePoint> ParseVelodyneScan(const std::string& bytes, const std::string& name) {
  if (bytes.size() % kPointBytes != 0) {
    throw InputError("velodyne scan '" + name + "': size " + std::to_string(bytes.size()) +
                     " bytes is not a multiple of 16 (float32 x, y, z, reflectance per point)");
  }
  std::vector<VelodynePoint> points(bytes.size() / kPointBytes);
  const char* p = bytes.data();
  for (VelodynePoint& point : points) {
    point.x = LoadLeFloat(p);
    point.y = LoadLeFloat(p + 4);
    point.z = LoadLeFloat(p + 8);
    point.reflectance = LoadLeFloat(p + 12);
    p += kPointBytes;
  }
  return points;
}

std::vector<VelodynePoint> ReadVelodyneScan(const std::string& path) {
  return ParseVelodyneScan(ReadFileBytes(path, "velodyne scan"), path);
}

std::string VelodyneScanBytes(const std::vector<VelodynePoint>& points) {
  std::string bytes;
  bytes.reserve(points.size() * kPointBytes);
  for (const VelodynePoint& p : points) {
    AppendLeFloat(p.x, &bytes);
    AppendLeFloat(p.y, &bytes);
    AppendLeFloat(p.z, &bytes);
    AppendLeFloat(p.reflectance, &bytes);
  }
  return bytes;
}

void WriteVelodyneScan(const std::string& path, const std::vector<VelodynePoint>& points) {
  WriteFileBytes(path, "velodyne scan", VelodyneScanBytes(points));
}

}  // namespace zdepth::kitti
