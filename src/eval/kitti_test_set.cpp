#include "src/eval/kitti_test_set.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "src/io/disparity_png.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/velodyne.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

constexpr int kEvaluatedCamera = 2;  // the script evaluates camera 2 for every line
const char* kKittiGtFolder = "training/disp_noc_0";

std::string DefaultList(const TestSetOptions& o) {
  return o.filenames_file.empty() ? kitti::ResolveDataPath(o.gt_path, "eigen_test_files.txt") : o.filenames_file;
}

// f B of a disparity map's width for the kitti split.
double KittiFocalBaseline(const TestSetOptions& o, int width, const std::string& gt_file) {
  if (o.kitti_focal > 0.0) return o.kitti_focal * o.kitti_baseline;
  try {
    return kitti::KittiStereoFocalForWidth(width) * o.kitti_baseline;
  } catch (const std::invalid_argument& e) {
    throw InputError("ground truth '" + gt_file + "': " + e.what() + "; give --kitti_focal for other widths");
  }
}

// "<6 digits>_10": the stem of a KITTI 2015 reference frame.
bool IsKittiFrameStem(const std::string& stem) {
  if (stem.size() != 9 || stem.compare(6, 3, "_10") != 0) return false;
  for (int i = 0; i < 6; ++i)
    if (stem[i] < '0' || stem[i] > '9') return false;
  return true;
}

// Depth <-> disparity where known (> 0): z = f B / d.
Image Reciprocal(const Image& map, double focal_baseline) {
  Image out(map.width, map.height, 1, 0.0f);
  for (std::size_t i = 0; i < map.data.size(); ++i) {
    if (map.data[i] > 0.0f) out.data[i] = static_cast<float>(focal_baseline / map.data[i]);
  }
  return out;
}

std::vector<TestFrame> ListRawFrames(const TestSetOptions& o) {
  const std::string list = DefaultList(o);
  std::vector<TestFrame> frames;
  for (const kitti::StereoListEntry& e : kitti::ReadStereoList(list)) {
    kitti::KittiRawFrame f;
    try {
      f = kitti::ParseKittiRawPath(e.left);
    } catch (const std::invalid_argument& err) {
      throw InputError("file list '" + list + "' line " + std::to_string(e.line) + ": " + err.what());
    }
    TestFrame frame;
    frame.name = e.left;
    frame.calib_dir = kitti::ResolveDataPath(o.gt_path, kitti::CalibrationDir(f));
    if (o.split == EvalSplit::kEigen) {
      frame.image_file = kitti::ResolveDataPath(o.gt_path, e.left);
      frame.gt_file = kitti::ResolveDataPath(o.gt_path, kitti::VelodynePath(f));
    } else {
      frame.gt_file = kitti::ResolveDataPath(o.gt_path, kitti::GroundTruthDepthPath(f, kEvaluatedCamera));
    }
    frames.push_back(frame);
  }
  return frames;
}

std::vector<TestFrame> ListKittiFrames(const TestSetOptions& o) {
  std::vector<TestFrame> frames;
  const fs::path folder = fs::path(o.gt_path) / kKittiGtFolder;
  if (!o.filenames_file.empty()) {
    // monodepth's kitti_stereo_2015_test_files.txt: training/image_2/<id>_10.<ext> ...
    for (const kitti::StereoListEntry& e : kitti::ReadStereoList(o.filenames_file)) {
      const fs::path left(e.left);
      const std::string stem = left.stem().string();
      if (left.parent_path().filename() != "image_2" || !IsKittiFrameStem(stem)) {
        throw InputError("file list '" + o.filenames_file + "' line " + std::to_string(e.line) + ": '" + e.left +
                         "' is not of the form training/image_2/<6 digits>_10.<ext>");
      }
      frames.push_back({stem + ".png", "", (folder / (stem + ".png")).string(), ""});
    }
    return frames;
  }
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw InputError("ground truth folder '" + folder.string() + "': no such directory");
  }
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    const fs::path& p = entry.path();
    if (p.extension() == ".png" && IsKittiFrameStem(p.stem().string())) names.push_back(p.filename().string());
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) throw InputError("ground truth folder '" + folder.string() + "': no <6 digits>_10.png file");
  for (const std::string& name : names) frames.push_back({name, "", (folder / name).string(), ""});
  return frames;
}

}  // namespace

EvalSplit ParseEvalSplit(const std::string& text) {
  if (text == "eigen") return EvalSplit::kEigen;
  if (text == "kitti") return EvalSplit::kKitti;
  if (text == "dense") return EvalSplit::kDense;
  throw InputError("--split must be 'eigen', 'kitti' or 'dense', not '" + text + "'");
}

std::string EvalSplitName(EvalSplit split) {
  switch (split) {
    case EvalSplit::kEigen: return "eigen";
    case EvalSplit::kKitti: return "kitti";
    case EvalSplit::kDense: return "dense";
  }
  return "?";
}

std::vector<TestFrame> ListTestFrames(const TestSetOptions& options) {
  return options.split == EvalSplit::kKitti ? ListKittiFrames(options) : ListRawFrames(options);
}

std::string TestListSource(const TestSetOptions& options) {
  if (options.split != EvalSplit::kKitti) return DefaultList(options);
  if (!options.filenames_file.empty()) return options.filenames_file;
  return (fs::path(options.gt_path) / kKittiGtFolder).string();
}

const GroundTruthLoader::Calibration& GroundTruthLoader::CalibrationOf(const std::string& calib_dir) {
  auto it = calibrations_.find(calib_dir);
  if (it != calibrations_.end()) return it->second;
  const kitti::CalibrationFile cam_to_cam =
      kitti::CalibrationFile::Read(kitti::ResolveDataPath(calib_dir, kitti::kCamToCamFileName));
  Calibration c;
  const kitti::FocalBaseline fb = kitti::FocalLengthBaseline(cam_to_cam, kEvaluatedCamera);
  c.focal_baseline = fb.focal * fb.baseline;
  if (options_.split == EvalSplit::kEigen) {
    const kitti::CalibrationFile velo_to_cam =
        kitti::CalibrationFile::Read(kitti::ResolveDataPath(calib_dir, kitti::kVeloToCamFileName));
    c.velo_to_image = kitti::VelodyneToImageProjection(cam_to_cam, velo_to_cam, kEvaluatedCamera);
  }
  return calibrations_.emplace(calib_dir, c).first->second;
}

TestGroundTruth GroundTruthLoader::Load(const TestFrame& frame) {
  TestGroundTruth gt;
  switch (options_.split) {
    case EvalSplit::kEigen: {
      std::error_code ec;
      if (!fs::is_regular_file(frame.image_file, ec)) throw InputError("image '" + frame.image_file + "': no such file");
      const cv::Mat image = cv::imread(frame.image_file, cv::IMREAD_UNCHANGED);
      if (image.empty()) throw InputError("image '" + frame.image_file + "': cannot be decoded");
      const std::vector<kitti::VelodynePoint> scan = kitti::ReadVelodyneScan(frame.gt_file);
      const Calibration& c = CalibrationOf(frame.calib_dir);
      gt.depth = kitti::VelodyneDepthMap(scan, c.velo_to_image, image.cols, image.rows, options_.velodyne);
      gt.focal_baseline = c.focal_baseline;
      break;
    }
    case EvalSplit::kKitti: {
      gt.disparity = ReadDisparityPng(frame.gt_file);
      gt.focal_baseline = KittiFocalBaseline(options_, gt.disparity.width, frame.gt_file);
      gt.depth = Reciprocal(gt.disparity, gt.focal_baseline);
      break;
    }
    case EvalSplit::kDense: {
      gt.depth = kitti::ReadKittiDepthPng(frame.gt_file);
      gt.focal_baseline = CalibrationOf(frame.calib_dir).focal_baseline;
      gt.disparity = Reciprocal(gt.depth, gt.focal_baseline);
      break;
    }
  }
  return gt;
}

}  // namespace zdepth
