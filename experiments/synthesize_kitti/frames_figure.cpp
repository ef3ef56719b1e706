#include "experiments/synthesize_kitti/frames_figure.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "src/image/cv_convert.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/velodyne.h"
#include "src/kitti/velodyne_depth.h"
#include "src/viz/colour_maps.h"

namespace zdepth {
namespace {

constexpr double kTexturelessStd = 0.006;
constexpr double kDarkMean = 0.08;
constexpr int kWindow = 7;
constexpr double kNearestDepth = 4.0;  // metres at the top of the colour scale

cv::Mat Labelled(cv::Mat panel, const std::string& text) {
  cv::putText(panel, text, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 3, cv::LINE_AA);
  cv::putText(panel, text, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1, cv::LINE_AA);
  return panel;
}

cv::Mat RegionsOverlay(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey, CV_64F, 1.0 / 255.0);
  cv::Mat mean, mean_sq;
  cv::boxFilter(grey, mean, CV_64F, {kWindow, kWindow});
  cv::boxFilter(grey.mul(grey), mean_sq, CV_64F, {kWindow, kWindow});
  cv::Mat out = bgr.clone();
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const double m = mean.at<double>(y, x);
      const double sd = std::sqrt(std::max(0.0, mean_sq.at<double>(y, x) - m * m));
      cv::Vec3b& p = out.at<cv::Vec3b>(y, x);
      if (m < kDarkMean) {
        p = cv::Vec3b(static_cast<uchar>(0.4 * p[0] + 153), static_cast<uchar>(0.4 * p[1]), static_cast<uchar>(0.4 * p[2] + 153));
      } else if (sd < kTexturelessStd) {
        p = cv::Vec3b(static_cast<uchar>(0.4 * p[0] + 153), static_cast<uchar>(0.4 * p[1] + 60), static_cast<uchar>(0.4 * p[2]));
      }
    }
  return out;
}

}  // namespace

void DrawFramesFigure(const std::string& world_dir, const std::string& png_path, int frames) {
  namespace fs = std::filesystem;
  const std::vector<kitti::StereoListEntry> list =
      kitti::ReadStereoList((fs::path(world_dir) / "eigen_test_files.txt").string());
  std::vector<cv::Mat> rows;
  const int n = std::min<int>(frames, static_cast<int>(list.size()));
  for (int k = 0; k < n; ++k) {
    const kitti::StereoListEntry& e = list[static_cast<std::size_t>(k) * list.size() / n + list.size() / (2 * n)];
    const kitti::KittiRawFrame f = kitti::ParseKittiRawPath(e.left);
    const std::string image_path = kitti::ResolveDataPath(world_dir, e.left);
    const cv::Mat image = cv::imread(image_path, cv::IMREAD_COLOR);
    if (image.empty()) throw InputError("image '" + image_path + "': missing or unreadable");
    const fs::path calib = fs::path(world_dir) / kitti::CalibrationDir(f);
    const kitti::CamToCamCalibration cam = kitti::ReadCamToCamCalibration((calib / kitti::kCamToCamFileName).string());
    const kitti::VeloToCamCalibration velo = kitti::ReadVeloToCamCalibration((calib / kitti::kVeloToCamFileName).string());
    const kitti::FocalBaseline fb = kitti::FocalLengthBaseline(cam.cameras[2].P_rect, cam.cameras[3].P_rect, 2);
    const Image depth = kitti::ReadKittiDepthPng(kitti::ResolveDataPath(world_dir, kitti::GroundTruthDepthPath(f, 2)));
    const std::vector<kitti::VelodynePoint> scan =
        kitti::ReadVelodyneScan(kitti::ResolveDataPath(world_dir, kitti::VelodynePath(f)));

    Image disparity(depth.width, depth.height, 1);
    for (std::size_t i = 0; i < depth.data.size(); ++i)
      disparity.data[i] = depth.data[i] > 0.0f ? static_cast<float>(fb.focal * fb.baseline / depth.data[i]) : 0.0f;
    const double max_disparity = fb.focal * fb.baseline / kNearestDepth;
    cv::Mat with_points = image.clone();
    const auto projected = kitti::ProjectVelodyneScan(scan, kitti::VelodyneToImageProjection(cam, velo, 2),
                                                      image.cols, image.rows, kitti::VelodyneDepthKind::kCameraZ);
    Image one(1, 1, 1);
    for (const kitti::ProjectedVelodynePoint& p : projected) {
      if (p.depth <= 0.0) continue;
      one.data[0] = static_cast<float>(fb.focal * fb.baseline / p.depth);
      const cv::Vec3b c = ColourDisparity(one, max_disparity).at<cv::Vec3b>(0, 0);
      cv::circle(with_points, {p.col, p.row}, 1, cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
    }
    std::vector<cv::Mat> panels = {
        Labelled(with_points, "image_02 + velodyne (" + f.drive + " " + f.frame + ")"),
        Labelled(ColourDisparity(disparity, max_disparity), "dense depth as f B / Z (black: sky)"),
        Labelled(RegionsOverlay(image), "textureless (blue), dark (magenta)")};
    cv::Mat row;
    cv::hconcat(panels, row);
    rows.push_back(row);
  }
  if (rows.empty()) throw std::runtime_error("figure: no frame in " + world_dir + "/eigen_test_files.txt");
  cv::Mat figure;
  cv::vconcat(rows, figure);
  if (figure.cols > 1800) cv::resize(figure, figure, {}, 1800.0 / figure.cols, 1800.0 / figure.cols, cv::INTER_AREA);
  const fs::path parent = fs::path(png_path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  if (!cv::imwrite(png_path, figure)) throw std::runtime_error("cannot write " + png_path);
}

}  // namespace zdepth
