#ifndef ZDEPTH_TESTS_EVAL_KITTI_FIXTURE_H_
#define ZDEPTH_TESTS_EVAL_KITTI_FIXTURE_H_

// A tiny KITTI-layout world with exact ground truth, written with the src/kitti writers,
// for the evaluation tests (tests/eval_kitti_protocol_test.cpp) and the evaluate_kitti
// command-line tests (experiments/evaluate_kitti/make_fixture.cpp writes it to disk).
//
// Camera: 64 x 24 px, f = 32 px, principal point (32, 12), baseline 0.5 m, so f B = 16;
// R_rect_00 = I and velodyne -> camera = the axis swap (x_cam = -y_velo, y_cam = -z_velo,
// z_cam = x_velo), T = 0, so a velodyne point's x is its camera depth.
// Scene: a wall at 8 m filling rows 8..23 (disparity 16 / 8 = 2 px, exact in KITTI's
// 1/256 PNGs); rows 0..7 are sky (no GT).
//   raw:   2011_09_26/2011_09_26_drive_0001_sync/image_0{2,3}/data/000000000{0,1,2}.png
//          velodyne_points/data/<frame>.bin: one point per even column of rows 8..23
//            (32 x 16 = 512 points), projecting exactly onto its pixel centre + 1 (the
//            script's "- 1"), at x = 8 m;
//          proj_depth/groundtruth/image_02/<frame>.png: 8 m on rows 8..23, 0 above;
//          2011_09_26/calib_cam_to_cam.txt, calib_velo_to_cam.txt;
//          eigen_test_files.txt listing the 3 frames.
//   kitti: kitti2015/training/disp_noc_0/00000{0,1,2}_10.png: 2 px on rows 8..23, 0 above
//          (width 64 is not in the script's focal table: use kitti_focal = 32,
//          kitti_baseline = 0.5).
// Predictions (fraction of the width, full resolution, rows 0..7 set to 0): left half
// (columns 0..31) 2 / 64 (exact: depth 8 m), right half frame 0: 2 / 64, frame 1: 4 / 64
// (depth 4 m), frame 2: 6 / 64 (depth 16/6 m, a D1 outlier: error 4 px >= 3, 200 %).
// Confidence: 1 on the left half, 0 on the right half.
// For evaluate_disparity: disp_wall.pfm (2 px on the wall, +inf = unknown on the sky, as
// Middlebury marks it), disp_wall.npy (the same as (H, W) float32, 0 on the sky) and
// disp_wall_4px.pfm (4 px on the wall: every wall pixel 2 px off), half.png (32 x 12, 2 px)
// and zero.png (64 x 24, no known pixel).
// Bad-input variants: predictions of 2 images, a NaN, rank 2, dtype '<f8'; list files
// naming a frame without velodyne scan (frame 3 has images only) and one in a date folder
// without calibration (2011_09_27).

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/image/image.h"
#include "src/io/disparity_png.h"
#include "src/io/pfm.h"
#include "src/kitti/calibration.h"
#include "src/io/file_bytes.h"
#include "src/kitti/file_list.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/npy.h"
#include "src/kitti/velodyne.h"

namespace zdepth::testing {

struct EvalFixture {
  static constexpr int kWidth = 64;
  static constexpr int kHeight = 24;
  static constexpr double kFocal = 32.0;
  static constexpr double kBaseline = 0.5;
  static constexpr int kWallTop = 8;
  static constexpr double kWallDepth = 8.0;
  static constexpr int kFrames = 3;
  static constexpr const char* kDate = "2011_09_26";
  static constexpr const char* kDrive = "2011_09_26_drive_0001_sync";

  std::string root;  // raw root and eigen_test_files.txt
  std::string kitti_root() const { return root + "/kitti2015"; }
  std::string predictions() const { return root + "/disparities.npy"; }
  std::string confidence() const { return root + "/confidence.npy"; }
  std::string predictions_two() const { return root + "/disparities_2.npy"; }
  std::string predictions_nan() const { return root + "/disparities_nan.npy"; }
  std::string predictions_rank2() const { return root + "/disparities_rank2.npy"; }
  std::string predictions_f8() const { return root + "/disparities_f8.npy"; }
  std::string disparity_pfm() const { return root + "/disp_wall.pfm"; }
  std::string disparity_npy() const { return root + "/disp_wall.npy"; }
  std::string disparity_4px_pfm() const { return root + "/disp_wall_4px.pfm"; }
  std::string list_missing_velodyne() const { return root + "/list_missing_velodyne.txt"; }
  std::string list_missing_calibration() const { return root + "/list_missing_calibration.txt"; }
};

inline std::string FixtureFrame(int i) {
  std::string s = std::to_string(i);
  return std::string(10 - s.size(), '0') + s;
}

inline std::string FixtureImagePath(const std::string& date, const std::string& drive, int camera, int frame) {
  return date + "/" + drive + "/image_0" + std::to_string(camera) + "/data/" + FixtureFrame(frame) + ".png";
}

inline void FixtureMkdir(const std::string& dir) { std::filesystem::create_directories(dir); }

inline kitti::CamToCamCalibration FixtureCamToCam() {
  kitti::CamToCamCalibration c;
  c.calib_time = "09-Jan-2012 13:57:47";
  for (int k = 0; k < 4; ++k) {
    kitti::CameraCalibration& cam = c.cameras[k];
    cam.S = {EvalFixture::kWidth, EvalFixture::kHeight};
    cam.S_rect = cam.S;
    cam.K << EvalFixture::kFocal, 0, 32, 0, EvalFixture::kFocal, 12, 0, 0, 1;
    cam.P_rect << EvalFixture::kFocal, 0, 32, 0, 0, EvalFixture::kFocal, 12, 0, 0, 0, 1, 0;
  }
  // Camera 3 sits kBaseline right of camera 2 (both relative to camera 0: 0 and +B).
  c.cameras[3].P_rect(0, 3) = -EvalFixture::kFocal * EvalFixture::kBaseline;
  return c;
}

inline kitti::VeloToCamCalibration FixtureVeloToCam() {
  kitti::VeloToCamCalibration v;
  v.calib_time = "15-Mar-2012 11:37:16";
  v.R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return v;
}

// The velodyne point seen at pixel (col, row) at depth x: u = f (-y) / x + 32 = col + 1.
inline kitti::VelodynePoint FixturePoint(int col, int row, double x) {
  kitti::VelodynePoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(-(col + 1 - 32.0) * x / EvalFixture::kFocal);
  p.z = static_cast<float>(-(row + 1 - 12.0) * x / EvalFixture::kFocal);
  p.reflectance = 0.5f;
  return p;
}

inline Image FixtureMap(double wall_value) {
  Image map(EvalFixture::kWidth, EvalFixture::kHeight, 1, 0.0f);
  for (int y = EvalFixture::kWallTop; y < EvalFixture::kHeight; ++y)
    for (int x = 0; x < EvalFixture::kWidth; ++x) map.at(0, y, x) = static_cast<float>(wall_value);
  return map;
}

// Right-half disparity of frame i in pixels.
inline double FixtureRightDisparity(int frame) { return frame == 0 ? 2.0 : frame == 1 ? 4.0 : 6.0; }

inline Image FixturePrediction(int frame) {
  Image p(EvalFixture::kWidth, EvalFixture::kHeight, 1, 0.0f);
  for (int y = EvalFixture::kWallTop; y < EvalFixture::kHeight; ++y)
    for (int x = 0; x < EvalFixture::kWidth; ++x)
      p.at(0, y, x) = static_cast<float>((x < 32 ? 2.0 : FixtureRightDisparity(frame)) / EvalFixture::kWidth);
  return p;
}

inline Image FixtureConfidence() {
  Image c(EvalFixture::kWidth, EvalFixture::kHeight, 1, 0.0f);
  for (int y = 0; y < EvalFixture::kHeight; ++y)
    for (int x = 0; x < 32; ++x) c.at(0, y, x) = 1.0f;
  return c;
}

// Replaces `from` by `to` in an .npy header, padding with spaces so the header keeps its length.
inline std::string EditNpyHeader(std::string bytes, const std::string& from, std::string to) {
  const std::size_t at = bytes.find(from);
  if (at == std::string::npos || to.size() > from.size()) throw std::logic_error("EditNpyHeader: bad edit");
  bytes.replace(at, from.size(), to + std::string(from.size() - to.size(), ' '));
  return bytes;
}

inline void WriteFixtureFrame(const std::string& root, const std::string& date, const std::string& drive, int frame,
                              bool with_velodyne) {
  const std::string drive_dir = root + "/" + date + "/" + drive;
  cv::Mat grey(EvalFixture::kHeight, EvalFixture::kWidth, CV_8UC1);
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x) grey.at<unsigned char>(y, x) = static_cast<unsigned char>((x * 7 + y * 13) % 256);
  for (int camera : {2, 3}) {
    const std::string path = root + "/" + FixtureImagePath(date, drive, camera, frame);
    FixtureMkdir(std::filesystem::path(path).parent_path().string());
    if (!cv::imwrite(path, grey)) throw std::runtime_error("cannot write " + path);
  }
  if (with_velodyne) {
    std::vector<kitti::VelodynePoint> scan;
    for (int row = EvalFixture::kWallTop; row < EvalFixture::kHeight; ++row)
      for (int col = 0; col < EvalFixture::kWidth; col += 2) scan.push_back(FixturePoint(col, row, EvalFixture::kWallDepth));
    FixtureMkdir(drive_dir + "/velodyne_points/data");
    kitti::WriteVelodyneScan(drive_dir + "/velodyne_points/data/" + FixtureFrame(frame) + ".bin", scan);
  }
  FixtureMkdir(drive_dir + "/proj_depth/groundtruth/image_02");
  kitti::WriteKittiDepthPng(drive_dir + "/proj_depth/groundtruth/image_02/" + FixtureFrame(frame) + ".png",
                            FixtureMap(EvalFixture::kWallDepth));
}

inline EvalFixture WriteEvalFixture(const std::string& root) {
  EvalFixture f;
  f.root = root;
  std::filesystem::remove_all(root);
  FixtureMkdir(root + "/" + EvalFixture::kDate);
  kitti::WriteCamToCamCalibration(root + "/" + EvalFixture::kDate + "/" + kitti::kCamToCamFileName, FixtureCamToCam());
  kitti::WriteVeloToCamCalibration(root + "/" + EvalFixture::kDate + "/" + kitti::kVeloToCamFileName,
                                   FixtureVeloToCam());
  std::vector<kitti::StereoListEntry> list;
  for (int i = 0; i < EvalFixture::kFrames; ++i) {
    WriteFixtureFrame(root, EvalFixture::kDate, EvalFixture::kDrive, i, true);
    list.push_back({FixtureImagePath(EvalFixture::kDate, EvalFixture::kDrive, 2, i),
                    FixtureImagePath(EvalFixture::kDate, EvalFixture::kDrive, 3, i), 0});
  }
  kitti::WriteStereoList(root + "/eigen_test_files.txt", list);

  // Frame 3 without a scan; a drive of 2011_09_27 without calibration files.
  WriteFixtureFrame(root, EvalFixture::kDate, EvalFixture::kDrive, 3, false);
  std::vector<kitti::StereoListEntry> no_velodyne = list;
  no_velodyne[1] = {FixtureImagePath(EvalFixture::kDate, EvalFixture::kDrive, 2, 3),
                    FixtureImagePath(EvalFixture::kDate, EvalFixture::kDrive, 3, 3), 0};
  kitti::WriteStereoList(f.list_missing_velodyne(), no_velodyne);
  const std::string other_drive = "2011_09_27_drive_0002_sync";
  WriteFixtureFrame(root, "2011_09_27", other_drive, 0, true);
  std::vector<kitti::StereoListEntry> no_calibration = list;
  no_calibration[2] = {FixtureImagePath("2011_09_27", other_drive, 2, 0), FixtureImagePath("2011_09_27", other_drive, 3, 0), 0};
  kitti::WriteStereoList(f.list_missing_calibration(), no_calibration);

  const std::string disp_dir = f.kitti_root() + "/training/disp_noc_0";
  FixtureMkdir(disp_dir);
  for (int i = 0; i < EvalFixture::kFrames; ++i) {
    WriteDisparityPng(disp_dir + "/00000" + std::to_string(i) + "_10.png", FixtureMap(2.0));
  }

  const double wall_disparity = EvalFixture::kFocal * EvalFixture::kBaseline / EvalFixture::kWallDepth;
  Image pfm = FixtureMap(wall_disparity);
  for (int y = 0; y < EvalFixture::kWallTop; ++y)
    for (int x = 0; x < EvalFixture::kWidth; ++x) pfm.at(0, y, x) = std::numeric_limits<float>::infinity();
  WritePfm(f.disparity_pfm(), pfm);
  WritePfm(f.disparity_4px_pfm(), FixtureMap(2 * wall_disparity));
  WriteDisparityPng(root + "/half.png", Image(EvalFixture::kWidth / 2, EvalFixture::kHeight / 2, 1, 2.0f));
  WriteDisparityPng(root + "/zero.png", Image(EvalFixture::kWidth, EvalFixture::kHeight, 1, 0.0f));
  WriteFileBytes(f.disparity_npy(), "npy",
                        EditNpyHeader(kitti::NpyFloatStackBytes(kitti::StackImages({FixtureMap(wall_disparity)})),
                                      "(1, 24, 64)", "(24, 64)"));

  std::vector<Image> predictions, confidences;
  for (int i = 0; i < EvalFixture::kFrames; ++i) {
    predictions.push_back(FixturePrediction(i));
    confidences.push_back(FixtureConfidence());
  }
  kitti::WriteNpyFloatStack(f.predictions(), kitti::StackImages(predictions));
  kitti::WriteNpyFloatStack(f.confidence(), kitti::StackImages(confidences));
  kitti::WriteNpyFloatStack(f.predictions_two(), kitti::StackImages({predictions[0], predictions[1]}));
  std::vector<Image> with_nan = predictions;
  with_nan[2].at(0, 20, 40) = std::numeric_limits<float>::quiet_NaN();
  kitti::WriteNpyFloatStack(f.predictions_nan(), kitti::StackImages(with_nan));
  const std::string one = kitti::NpyFloatStackBytes(kitti::StackImages({predictions[0]}));
  WriteFileBytes(f.predictions_rank2(), "npy", EditNpyHeader(one, "(1, 24, 64)", "(24, 64)"));
  WriteFileBytes(f.predictions_f8(), "npy", EditNpyHeader(kitti::NpyFloatStackBytes(kitti::StackImages(predictions)), "<f4", "<f8"));
  return f;
}

}  // namespace zdepth::testing

#endif  // ZDEPTH_TESTS_EVAL_KITTI_FIXTURE_H_
