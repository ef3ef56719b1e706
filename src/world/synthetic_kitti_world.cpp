#include "src/world/synthetic_kitti_world.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "src/io/disparity_png.h"
#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/velodyne.h"
#include "src/world/camera_renderer.h"
#include "src/world/hash_noise.h"
#include "src/world/kitti_rig.h"
#include "src/world/street_scene.h"
#include "src/world/sun_shadow_map.h"
#include "src/world/texture_library.h"
#include "src/world/velodyne_scanner.h"
#include "src/world/world_readme.h"

namespace zdepth {
namespace world {
namespace {

namespace fs = std::filesystem;

// Rendering and index parameters (not science knobs: they change speed, not the world).
constexpr double kShadowTexel = 0.12;    // metres
constexpr double kShadowMargin = 30.0;   // ground beyond the outermost primitive
constexpr int kShadowMaxSide = 3000;
constexpr double kBehindCamera = 30.0;   // primitives kept behind / ahead of the car
constexpr double kAheadOfCamera = 260.0;
constexpr double kOcclusionTolerance = 0.01;  // relative depth step that counts as occluded
constexpr int kPhotoMaxSide = 512;
constexpr double kPhotoMetres = 6.0;

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Validate(const WorldOptions& o) {
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  if (o.out.empty()) fail("--out must not be empty");
  if (o.drives < 2) fail("--drives must be >= 2 (train and test drives are disjoint)");
  if (o.test_drives < 1 || o.test_drives >= o.drives) fail("--test_drives must be in [1, drives - 1]");
  if (o.frames < 1 || o.frames > 100000) fail("--frames must be in [1, 100000]");
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    fail("--width and --height must be in [16, 8192]");
  if (o.format != "jpg" && o.format != "png") fail("--format must be jpg or png, not '" + o.format + "'");
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100) fail("--jpeg_quality must be in [1, 100]");
  if (!(o.right_photometric_jitter >= 0.0 && o.right_photometric_jitter <= 5.0))
    fail("--right_photometric_jitter must be in [0, 5]");
  const CameraEffectsOptions& e = o.effects;
  if (!(e.auto_exposure >= 0.0 && e.auto_exposure <= 1.0)) fail("--auto_exposure must be in [0, 1]");
  if (!(e.vignetting >= 0.0 && e.vignetting <= 0.6)) fail("--vignetting must be in [0, 0.6]");
  if (!(e.response_difference >= 0.0 && e.response_difference <= 1.0))
    fail("--response_difference must be in [0, 1]");
  if (!(e.specular >= 0.0 && e.specular <= 2.0)) fail("--specular must be in [0, 2]");
  if (o.val_every < 2) fail("--val_every must be >= 2");
  if (o.stereo_frames < 0) fail("--stereo_frames must be >= 0");
  if (o.velodyne != "test" && o.velodyne != "all") fail("--velodyne must be test or all, not '" + o.velodyne + "'");
  if (!(o.velodyne_azimuth_step >= 0.01 && o.velodyne_azimuth_step <= 10.0))
    fail("--velodyne_azimuth_step must be in [0.01, 10] degrees");
  if (!(o.velodyne_range_noise >= 0.0 && o.velodyne_range_noise <= 1.0))
    fail("--velodyne_range_noise must be in [0, 1] m");
  if (o.drives > 9999) fail("--drives must be <= 9999 (4-digit drive numbers)");
}

void MakeDirs(const fs::path& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw std::runtime_error("cannot create folder " + p.string() + ": " + ec.message());
}

std::string FrameId(int frame) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%010d", frame);
  return buf;
}

void WriteImage(const std::string& path, const cv::Mat& image, const std::vector<int>& params) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, params);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write image " + path + ": " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write image " + path);
}

Image DepthImage(const CameraFrame& frame, int width, int height) {
  Image d(width, height, 1);
  std::copy(frame.depth.begin(), frame.depth.end(), d.data.begin());
  return d;
}

// KITTI 2015 maps of the left view: occ = f B / Z wherever the left camera has depth; noc
// leaves out pixels whose point the right camera does not see (hidden behind something
// nearer, or outside its image).
void StereoDisparities(const CameraFrame& left, const CameraFrame& right, const RectifiedCamera& cam2,
                       const RectifiedCamera& cam3, double focal, double baseline, Image* occ, Image* noc) {
  const int W = cam2.width, H = cam2.height;
  *occ = Image(W, H, 1);
  *noc = Image(W, H, 1);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * W + x;
      const double z = left.depth[k];
      if (z <= 0.0) continue;
      const double d = focal * baseline / z;
      occ->at(0, y, x) = static_cast<float>(d);
      const long xr = std::lround(x - d);
      if (xr < 0 || xr >= W) continue;
      const double z_right = right.depth[static_cast<std::size_t>(y) * W + xr];
      const double z_point = z - cam2.tz + cam3.tz;  // the same point's depth in camera 3
      if (z_right <= 0.0 || z_right < z_point * (1.0 - kOcclusionTolerance) - 0.02) continue;
      noc->at(0, y, x) = static_cast<float>(d);
    }
}

// Runs the independent writes of one frame on the OpenMP threads; rethrows the first error.
void RunTasks(const std::vector<std::function<void()>>& tasks) {
  std::string error;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < static_cast<int>(tasks.size()); ++i) {
    try {
      tasks[i]();
    } catch (const std::exception& e) {
#pragma omp critical
      if (error.empty()) error = e.what();
    }
  }
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace

std::string DriveName(const WorldOptions& o, int drive) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_drive_%04d_sync", drive + 1);
  return o.date + buf;
}

std::string WorldCommand(const WorldOptions& o) {
  std::ostringstream s;
  s << "synthesize_kitti --drives " << o.drives << " --frames " << o.frames << " --width " << o.width
    << " --height " << o.height << " --format " << o.format << " --seed " << o.seed
    << " --right_photometric_jitter " << o.right_photometric_jitter << " --auto_exposure "
    << o.effects.auto_exposure << " --vignetting " << o.effects.vignetting << " --response_difference "
    << o.effects.response_difference << " --specular " << o.effects.specular;
  if (!o.textures.empty()) s << " --textures " << o.textures;
  s << " --test_drives " << o.test_drives << " --val_every " << o.val_every << " --stereo_frames "
    << o.stereo_frames << " --velodyne " << o.velodyne << " --velodyne_azimuth_step " << o.velodyne_azimuth_step
    << " --velodyne_range_noise " << o.velodyne_range_noise << " --jpeg_quality " << o.jpeg_quality
    << " --antialias=" << (o.antialias ? "true" : "false") << " --shot_noise " << o.noise.shot
    << " --read_noise " << o.noise.read;
  return s.str();
}

WorldSummary GenerateWorld(const WorldOptions& o, const std::function<void(int, int)>& progress) {
  Validate(o);
  std::unique_ptr<TextureLibrary> photos;
  if (!o.textures.empty()) {
    photos = std::make_unique<TextureLibrary>(TextureLibrary::Load(o.textures, kPhotoMaxSide, kPhotoMetres));
  }
  const fs::path root(o.out);
  const fs::path date_dir = root / o.date;
  MakeDirs(date_dir);

  const kitti::CamToCamCalibration cam_to_cam = Kitti20110926CamToCam(o.width, o.height);
  const kitti::VeloToCamCalibration velo_to_cam = Kitti20110926VeloToCam();
  kitti::WriteCamToCamCalibration((date_dir / kitti::kCamToCamFileName).string(), cam_to_cam);
  kitti::WriteVeloToCamCalibration((date_dir / kitti::kVeloToCamFileName).string(), velo_to_cam);
  const RectifiedCamera cam2 = CameraFromProjection(cam_to_cam.cameras[2].P_rect, o.width, o.height);
  const RectifiedCamera cam3 = CameraFromProjection(cam_to_cam.cameras[3].P_rect, o.width, o.height);
  const Rigid rect0_from_velo = VelodyneToRectified(cam_to_cam, velo_to_cam);
  const Rigid velo_from_rect0 = Inverse(rect0_from_velo);
  const kitti::FocalBaseline fb =
      kitti::FocalLengthBaseline(cam_to_cam.cameras[2].P_rect, cam_to_cam.cameras[3].P_rect, 2);


  const int first_test = o.drives - o.test_drives;
  const int test_frames = o.test_drives * o.frames;
  std::set<int> stereo_picks;  // positions among the test frames
  const int stereo_count = std::min(o.stereo_frames, test_frames);
  for (int k = 0; k < stereo_count; ++k)
    stereo_picks.insert(static_cast<int>(static_cast<long long>(k) * test_frames / stereo_count));
  const fs::path stereo_dir = root / "kitti2015" / "training";
  if (stereo_count > 0)
    for (const char* sub : {"image_2", "image_3", "disp_noc_0", "disp_occ_0"}) MakeDirs(stereo_dir / sub);

  const std::vector<int> image_params =
      o.format == "jpg" ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality} : std::vector<int>{};
  RenderSettings settings;
  settings.antialias = o.antialias;
  VelodyneSettings lidar;
  lidar.azimuth_step_deg = o.velodyne_azimuth_step;
  lidar.range_noise = o.velodyne_range_noise;

  // The lenses and tone curves belong to the cameras: the same in every drive.
  const Vignetting left_lens = CameraVignetting(o.seed, kLeftCamera, o.effects.vignetting, o.width, o.height);
  const Vignetting right_lens = CameraVignetting(o.seed, kRightCamera, o.effects.vignetting, o.width, o.height);
  const double left_tone = CameraResponseCurve(o.seed, kLeftCamera, o.effects.response_difference);
  const double right_tone = CameraResponseCurve(o.seed, kRightCamera, o.effects.response_difference);

  WorldSummary summary;
  std::vector<kitti::StereoListEntry> train, val, test;
  std::vector<DriveStatistics> drive_stats;
  std::ostringstream stereo_index;
  const int total = o.drives * o.frames;
  long long antialiased = 0, pixels = 0;
  int test_position = 0;
  for (int d = 0; d < o.drives; ++d) {
    const bool is_test = d >= first_test;
    const bool scans = is_test || o.velodyne == "all";
    SceneOptions scene_options;
    scene_options.frames = o.frames;
    scene_options.photos = photos ? photos->size() : 0;
    const StreetScene scene = GenerateStreetScene(o.seed, d, scene_options);
    auto t0 = std::chrono::steady_clock::now();
    const SunShadowMap shadows(scene.statics, scene.light.to_sun, kShadowTexel, kShadowMargin, kShadowMaxSide);
    summary.seconds_shadow_maps += Since(t0);
    CameraResponse left_response;
    left_response.tone = left_tone;
    CameraResponse right_response = RightCameraResponse(o.seed, d, o.right_photometric_jitter);
    right_response.tone = right_tone;
    drive_stats.push_back(DescribeDrive(scene, DriveName(o, d), is_test, right_response));

    const std::string drive = DriveName(o, d);
    const fs::path drive_dir = date_dir / drive;
    const std::string rel = o.date + "/" + drive;
    for (const char* sub : {"image_02/data", "image_03/data", "proj_depth/groundtruth/image_02",
                            "proj_depth/groundtruth/image_03"})
      MakeDirs(drive_dir / sub);
    if (scans) MakeDirs(drive_dir / "velodyne_points" / "data");

    for (int f = 0; f < o.frames; ++f) {
      const std::string id = FrameId(f);
      const Rigid world_from_velo = VelodynePose(scene, f);
      const Rigid world_from_rect0 = world_from_velo * velo_from_rect0;
      const double s = scene.start_s + scene.step * f;
      ShadingContext ctx;
      ctx.scene = &scene;
      std::size_t first_moving = 0;
      const std::vector<Primitive> prims = FramePrimitives(scene, f, s - kBehindCamera, s + kAheadOfCamera, &first_moving);
      ctx.primitives = &prims;
      ctx.first_moving = first_moving;
      ctx.shadows = &shadows;
      ctx.photos = photos.get();
      ctx.specular = o.effects.specular;
      t0 = std::chrono::steady_clock::now();
      CameraFrame left = RenderCamera(ctx, cam2, world_from_rect0, settings);
      CameraFrame right = RenderCamera(ctx, cam3, world_from_rect0, settings);
      ApplyVignetting(left_lens, &left.radiance);
      ApplyVignetting(right_lens, &right.radiance);
      antialiased += left.antialiased_pixels + right.antialiased_pixels;
      pixels += 2LL * o.width * o.height;

      StereoExposure exposure{ExposureGain(scene, f), ExposureGain(scene, f)};
      if (o.effects.auto_exposure > 0.0) {
        exposure = AutoExposure(exposure.left, MeteredLuminance(left.radiance), MeteredLuminance(right.radiance),
                                o.effects.auto_exposure, AutoExposureError(o.seed, d, f, kLeftCamera),
                                AutoExposureError(o.seed, d, f, kRightCamera));
      }
      const std::uint64_t frame_seed = Hash(scene.seed, 0xF7ull, static_cast<std::uint64_t>(f));
      const cv::Mat left_image = FormImage(left.radiance, exposure.left, left_response, o.noise, Hash(frame_seed, 2));
      const cv::Mat right_image =
          FormImage(right.radiance, exposure.right, right_response, o.noise, Hash(frame_seed, 3));
      const Image left_depth = DepthImage(left, o.width, o.height);
      const Image right_depth = DepthImage(right, o.width, o.height);

      summary.seconds_render += Since(t0);
      std::vector<std::function<void()>> tasks;
      const std::string ext = "." + o.format;
      tasks.push_back([&] { WriteImage((drive_dir / "image_02/data" / (id + ext)).string(), left_image, image_params); });
      tasks.push_back([&] { WriteImage((drive_dir / "image_03/data" / (id + ext)).string(), right_image, image_params); });
      tasks.push_back([&] {
        kitti::WriteKittiDepthPng((drive_dir / "proj_depth/groundtruth/image_02" / (id + ".png")).string(), left_depth);
      });
      tasks.push_back([&] {
        kitti::WriteKittiDepthPng((drive_dir / "proj_depth/groundtruth/image_03" / (id + ".png")).string(), right_depth);
      });
      std::vector<kitti::VelodynePoint> cloud;
      if (scans) {
        t0 = std::chrono::steady_clock::now();
        const std::vector<float> points = ScanVelodyne(scene, prims, world_from_velo, lidar, Hash(frame_seed, 4));
        cloud.resize(points.size() / 4);
        for (std::size_t i = 0; i < cloud.size(); ++i)
          cloud[i] = {points[4 * i], points[4 * i + 1], points[4 * i + 2], points[4 * i + 3]};
        summary.velodyne_points += static_cast<long long>(cloud.size());
        summary.seconds_velodyne += Since(t0);
        ++summary.velodyne_scans;
        tasks.push_back([&] {
          kitti::WriteVelodyneScan((drive_dir / "velodyne_points/data" / (id + ".bin")).string(), cloud);
        });
      }
      Image occ, noc;
      std::string stereo_name;
      if (is_test && stereo_picks.count(test_position) > 0) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%06d_10.png", summary.stereo_frames);
        stereo_name = buf;
        stereo_index << stereo_name << " " << rel << "/image_02/data/" << id << ext << "\n";
        ++summary.stereo_frames;
        StereoDisparities(left, right, cam2, cam3, fb.focal, fb.baseline, &occ, &noc);
        tasks.push_back([&] { WriteImage((stereo_dir / "image_2" / stereo_name).string(), left_image, {}); });
        tasks.push_back([&] { WriteImage((stereo_dir / "image_3" / stereo_name).string(), right_image, {}); });
        tasks.push_back([&] { WriteDisparityPng((stereo_dir / "disp_occ_0" / stereo_name).string(), occ); });
        tasks.push_back([&] { WriteDisparityPng((stereo_dir / "disp_noc_0" / stereo_name).string(), noc); });
      }
      t0 = std::chrono::steady_clock::now();
      RunTasks(tasks);
      summary.seconds_write += Since(t0);
      if (is_test) ++test_position;

      const kitti::StereoListEntry entry{rel + "/image_02/data/" + id + ext, rel + "/image_03/data/" + id + ext, 0};
      if (is_test) {
        test.push_back(entry);
      } else if (f % o.val_every == o.val_every / 2) {
        val.push_back(entry);
      } else {
        train.push_back(entry);
      }
      ++summary.frames;
      if (progress) progress(summary.frames, total);
    }
  }

  MakeDirs(root / "splits");
  kitti::WriteStereoList((root / "splits" / "train_files.txt").string(), train);
  kitti::WriteStereoList((root / "splits" / "val_files.txt").string(), val);
  kitti::WriteStereoList((root / "splits" / "test_files.txt").string(), test);
  kitti::WriteStereoList((root / "eigen_test_files.txt").string(), test);
  if (stereo_count > 0) {
    std::ofstream index((root / "kitti2015" / "frames.txt").string(), std::ios::binary);
    index << stereo_index.str();
    if (!index) throw std::runtime_error("cannot write " + (root / "kitti2015" / "frames.txt").string());
  }
  summary.train = static_cast<int>(train.size());
  summary.val = static_cast<int>(val.size());
  summary.test = static_cast<int>(test.size());
  summary.antialiased_fraction = pixels > 0 ? static_cast<double>(antialiased) / pixels : 0.0;
  WriteWorldReadme((root / "README.md").string(), o, WorldCommand(o), cam_to_cam, fb.focal, fb.baseline,
                   drive_stats, summary, photos ? photos->names() : std::vector<std::string>{});
  return summary;
}

}  // namespace world
}  // namespace zdepth
