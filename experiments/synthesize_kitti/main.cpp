// The synthetic street world in KITTI's raw layout (issue 10): rectified stereo pairs,
// dense depth, velodyne scans, KITTI calibration, a KITTI 2015 style stereo folder and
// monodepth split files. See src/world/synthetic_kitti_world.h for the layout.
//
//   build/experiments/synthesize_kitti                     # the default world
//   build/experiments/synthesize_kitti --drives 2 --frames 3 --width 320 --height 96 --out /tmp/w
//   build/experiments/synthesize_kitti --figure results/synthetic_kitti/frames.png   # picture of a world
//
// flags -> validate -> generate (progress with ETA) -> report counts, time and size.

#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "experiments/synthesize_kitti/frames_figure.h"
#include "experiments/synthesize_kitti/progress_meter.h"
#include "src/world/synthetic_kitti_world.h"

DEFINE_string(out, "data/synthetic_kitti", "Output folder (created; git-ignored by default).");
DEFINE_int32(drives, 9, "Number of drives (streets).");
DEFINE_int32(frames, 100, "Frames per drive (about 1 m apart).");
DEFINE_int32(width, 1242, "Image width (KITTI: 1242); the calibration is rescaled to it.");
DEFINE_int32(height, 375, "Image height (KITTI: 375).");
DEFINE_string(format, "jpg", "Image format: jpg (as monodepth stores KITTI) or png.");
DEFINE_int32(jpeg_quality, 92, "JPEG quality (monodepth's conversion uses 92).");
DEFINE_uint64(seed, 1, "World seed: the same seed and flags give byte-identical files.");
DEFINE_double(right_photometric_jitter, 1.0,
              "Strength of the right camera's gain / bias / gamma difference (1 = mild: gain +-6 %, "
              "bias +-0.01, gamma +-5 %; 0 = identical cameras).");
// Local and per-frame differences of real cameras (src/world/camera_effects.h, issue 25);
// experiments/study/full.conf's real-camera world sets 1, 0.3, 0.4, 1.
DEFINE_double(auto_exposure, 0.0,
              "Each camera meters its own frame (centre-weighted) and its exposure loop hunts by "
              "+-0.15 stop per frame: 0 = one shared exposure, 1 = full per-camera auto-exposure.");
DEFINE_double(vignetting, 0.0,
              "Lens fall-off at the half diagonal, per camera (strength x (1 +- 0.3), centre within "
              "+-5 % x strength of the image centre); 0 = none, KITTI-like lenses about 0.3.");
DEFINE_double(response_difference, 0.0,
              "Tone curves after the gamma encoding: the left camera an S-curve, the right its inverse, "
              "of size in [0.5, 1] x this; 0 = identical curves.");
DEFINE_double(specular, 0.0,
              "View-dependent highlights and sky reflections on car paint and glass (Schlick Fresnel, "
              "Blinn-Phong lobes); 0 = every surface Lambertian, 1 = clear coat and glass.");
DEFINE_string(textures, "", "Optional folder of .jpg/.png photographs used on some façades "
                            "(e.g. /usr/share/doc/opencv-doc/examples/data).");
DEFINE_int32(test_drives, 2, "The last N drives are test drives (disjoint from train/val).");
DEFINE_int32(val_every, 20, "Every N-th frame of a train drive goes to val_files.txt.");
DEFINE_int32(stereo_frames, 200, "KITTI 2015 folder: up to N test frames, evenly spaced.");
DEFINE_string(velodyne, "test", "Drives with velodyne scans: test (what the evaluation reads) or all.");
DEFINE_double(velodyne_azimuth_step, 0.25,
              "Velodyne azimuth step in degrees: 0.25 gives ~92k points (1.5 MB) per scan, which keeps "
              "the default world under 1 GB (KITTI's HDL-64E at 10 Hz: ~0.17 deg, ~120k points); 0.09 is "
              "the sensor's finest step (at 5 Hz), 3.9 MB per scan.");
DEFINE_double(velodyne_range_noise, 0.01, "Velodyne range noise sigma in metres.");
DEFINE_bool(antialias, true, "2 x 2 supersampling of pixels at geometric edges.");
DEFINE_double(shot_noise, 2e-4, "Sensor shot-noise variance per unit of linear signal.");
DEFINE_double(read_noise, 0.002, "Sensor read-noise sigma (linear units).");
DEFINE_int32(threads, 0, "OpenMP threads (0 = all cores); the output does not depend on it.");
DEFINE_string(figure, "", "Instead of generating: draw a few frames of the world in --out into this PNG.");
DEFINE_int32(figure_frames, 3, "Frames in the --figure picture.");

namespace zdepth {
namespace {

world::WorldOptions OptionsFromFlags() {
  world::WorldOptions o;
  o.out = FLAGS_out;
  o.drives = FLAGS_drives;
  o.frames = FLAGS_frames;
  o.width = FLAGS_width;
  o.height = FLAGS_height;
  o.format = FLAGS_format;
  o.jpeg_quality = FLAGS_jpeg_quality;
  o.seed = FLAGS_seed;
  o.right_photometric_jitter = FLAGS_right_photometric_jitter;
  o.effects.auto_exposure = FLAGS_auto_exposure;
  o.effects.vignetting = FLAGS_vignetting;
  o.effects.response_difference = FLAGS_response_difference;
  o.effects.specular = FLAGS_specular;
  o.textures = FLAGS_textures;
  o.test_drives = FLAGS_test_drives;
  o.val_every = FLAGS_val_every;
  o.stereo_frames = FLAGS_stereo_frames;
  o.velodyne = FLAGS_velodyne;
  o.velodyne_azimuth_step = FLAGS_velodyne_azimuth_step;
  o.velodyne_range_noise = FLAGS_velodyne_range_noise;
  o.antialias = FLAGS_antialias;
  o.noise.shot = FLAGS_shot_noise;
  o.noise.read = FLAGS_read_noise;
  return o;
}

long long FolderBytes(const std::string& dir) {
  long long bytes = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) bytes += static_cast<long long>(e.file_size());
  return bytes;
}

int Generate() {
  const world::WorldOptions options = OptionsFromFlags();
  std::printf("synthesize_kitti: %d drives x %d frames at %dx%d (%s), seed %llu, %d threads -> %s\n",
              options.drives, options.frames, options.width, options.height, options.format.c_str(),
              static_cast<unsigned long long>(options.seed), omp_get_max_threads(), options.out.c_str());
  ProgressMeter meter("frames");
  const world::WorldSummary s =
      world::GenerateWorld(options, [&meter](int done, int total) { meter.Update(done, total); });
  const double seconds = meter.Seconds();
  const long long bytes = FolderBytes(options.out);
  std::printf("synthesize_kitti: %d frames (%d train, %d val, %d test), %d velodyne scans (%lld points), "
              "%d KITTI 2015 frames\n",
              s.frames, s.train, s.val, s.test, s.velodyne_scans, s.velodyne_points, s.stereo_frames);
  std::printf("synthesize_kitti: stages: shadow maps %.1f s, rendering %.1f s, velodyne %.1f s, encoding + "
              "writing %.1f s\n",
              s.seconds_shadow_maps, s.seconds_render, s.seconds_velodyne, s.seconds_write);
  std::printf("synthesize_kitti: %.1f s (%.3f s per frame), %.1f MB in %s\n", seconds, seconds / s.frames,
              bytes / 1e6, options.out.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("synthetic street world in KITTI's raw layout (see docs/world.md)");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  if (argc > 1) {
    std::fprintf(stderr, "synthesize_kitti: error: unexpected argument '%s'\n", argv[1]);
    return 1;
  }
  if (FLAGS_threads < 0) {
    std::fprintf(stderr, "synthesize_kitti: error: --threads must be >= 0\n");
    return 1;
  }
  if (FLAGS_threads > 0) omp_set_num_threads(FLAGS_threads);
  try {
    if (!FLAGS_figure.empty()) {
      if (FLAGS_figure_frames < 1 || FLAGS_figure_frames > 12) throw std::invalid_argument("--figure_frames must be in [1, 12]");
      zdepth::DrawFramesFigure(FLAGS_out, FLAGS_figure, FLAGS_figure_frames);
      std::printf("synthesize_kitti: wrote %s\n", FLAGS_figure.c_str());
      return 0;
    }
    return zdepth::Generate();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "synthesize_kitti: error: %s\n", e.what());
    return 1;
  }
}
