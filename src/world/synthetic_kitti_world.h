#ifndef ZDEPTH_SRC_WORLD_SYNTHETIC_KITTI_WORLD_H_
#define ZDEPTH_SRC_WORLD_SYNTHETIC_KITTI_WORLD_H_

// Generates the synthetic street world in KITTI's raw layout (issue 10):
//
//   DIR/<date>/calib_cam_to_cam.txt, calib_velo_to_cam.txt     (src/kitti writers, every key)
//   DIR/<date>/<date>_drive_<NNNN>_sync/
//       image_02/data/<10 digits>.<jpg|png>, image_03/...       rectified colour pair
//       proj_depth/groundtruth/image_02/<10 digits>.png, image_03  dense Z, uint16 = m x 256
//       velodyne_points/data/<10 digits>.bin                     64-beam scans (see velodyne)
//   DIR/kitti2015/training/{image_2,image_3,disp_noc_0,disp_occ_0}/<6 digits>_10.png
//   DIR/kitti2015/frames.txt                                     which drive frame each is
//   DIR/splits/{train,val,test}_files.txt, DIR/eigen_test_files.txt  (monodepth lines)
//   DIR/README.md                                                camera, statistics, seed, command
//
// The last test_drives drives are the test drives (every frame in test_files.txt); of the
// other drives every val_every-th frame goes to val_files.txt and the rest to train. The
// output is a pure function of the options: the same options give byte-identical files.

#include <cstdint>
#include <functional>
#include <string>

#include "src/world/camera_effects.h"
#include "src/world/photometric_camera.h"

namespace zdepth {
namespace world {

struct WorldOptions {
  std::string out = "data/synthetic_kitti";
  int drives = 9;
  int frames = 100;
  int width = 1242;
  int height = 375;
  std::string format = "jpg";  // jpg | png
  int jpeg_quality = 92;       // monodepth's conversion quality
  std::uint64_t seed = 1;
  double right_photometric_jitter = 1.0;
  CameraEffectsOptions effects;  // auto-exposure, vignetting, response, specular: all off
  std::string textures;        // folder of photographs, empty = procedural only
  int test_drives = 2;
  int val_every = 20;
  int stereo_frames = 200;     // KITTI 2015 folder: at most this many test frames
  std::string velodyne = "test";  // which drives get scans: test | all
  double velodyne_azimuth_step = 0.25;  // ~92k points per scan (KITTI ~120k); 0.09 = HDL-64E at 5 Hz
  double velodyne_range_noise = 0.01;
  bool antialias = true;
  SensorNoise noise;
  std::string date = "2011_09_26";
};

struct WorldSummary {
  int frames = 0;            // frames rendered (each: two images, two depth maps)
  int velodyne_scans = 0;
  long long velodyne_points = 0;
  int stereo_frames = 0;
  int train = 0, val = 0, test = 0;
  double antialiased_fraction = 0.0;  // of rendered pixels
  // Wall-clock seconds per stage (not written to any file: timing is not deterministic).
  double seconds_shadow_maps = 0.0, seconds_render = 0.0, seconds_velodyne = 0.0, seconds_write = 0.0;
};

// progress(done, total) is called after every frame (from the calling thread).
// Throws std::invalid_argument for bad options and std::runtime_error (naming the file)
// when a file cannot be written.
WorldSummary GenerateWorld(const WorldOptions& options,
                           const std::function<void(int, int)>& progress);

// The options as a command line (without --out, so that it is the same for every folder).
std::string WorldCommand(const WorldOptions& options);

// "<date>_drive_<NNNN>_sync" for drive index d (drives are numbered from 1).
std::string DriveName(const WorldOptions& options, int drive);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_SYNTHETIC_KITTI_WORLD_H_
