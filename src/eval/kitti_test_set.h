#ifndef ZDEPTH_SRC_EVAL_KITTI_TEST_SET_H_
#define ZDEPTH_SRC_EVAL_KITTI_TEST_SET_H_

// The ground truth of the three evaluation splits, one test image at a time (a KITTI test
// set's GT does not fit in memory at once: 697 x 1242 x 375 floats is 1.3 GB).
//
//   eigen (Eigen et al. NIPS 2014, as monodepth's evaluate_kitti.py): the list is
//     --filenames_file or <gt_path>/eigen_test_files.txt, monodepth's line format, paths
//     relative to gt_path (the KITTI raw root). For each line's left image
//     <date>/<drive>/image_0k/data/<frame>.<ext>: the image file's own size (the script
//     reads the image for it), the scan <date>/<drive>/velodyne_points/data/<frame>.bin,
//     the calibration <date>/calib_{cam_to_cam,velo_to_cam}.txt; GT depth = the velodyne
//     depth map of src/kitti/velodyne_depth.h (velodyne-x depth, the script's quirks);
//     f, B = P_rect_02(0,0) and the P_rect_02/03 baseline (src/kitti/focal_baseline.h).
//     Camera 2 is used for every line, as the script does (it parses the camera from the
//     path and then appends 2 regardless).
//   kitti (Godard's split, KITTI 2015 stereo training): gt_path is the KITTI 2015 root;
//     GT disparity = training/disp_noc_0/<id>_10.png / 256 (0 = none). The images are every
//     <6 digits>_10.png of that folder in name order, or, with --filenames_file, the lines
//     of monodepth's kitti_stereo_2015_test_files.txt (training/image_2/<id>_10.<ext>, whose
//     GT is training/disp_noc_0/<id>_10.png). f = the script's table by image width
//     (1242: 721.5377, 1241: 718.856, 1224: 707.0493, 1238: 718.3351) unless kitti_focal > 0,
//     B = kitti_baseline (the script's 0.54 m; KITTI's real baseline is about 0.532 m).
//     GT depth = f B / disparity where the disparity is known.
//   dense (KITTI depth benchmark encoding; our synthetic world's dense GT): the list as for
//     eigen; GT depth = <date>/<drive>/proj_depth/groundtruth/image_02/<frame>.png / 256
//     (0 = none); f, B from the date's calib_cam_to_cam.txt as for eigen; GT disparity =
//     f B / depth where the depth is known.
//
// Every missing or malformed file is an InputError (src/io/stereo_pair.h) naming it.

#include <map>
#include <string>
#include <vector>

#include "src/image/image.h"
#include "src/kitti/velodyne_depth.h"

namespace zdepth {

enum class EvalSplit { kEigen, kKitti, kDense };

// "eigen" / "kitti" / "dense"; throws InputError naming the text otherwise.
EvalSplit ParseEvalSplit(const std::string& text);
std::string EvalSplitName(EvalSplit split);

struct TestSetOptions {
  EvalSplit split = EvalSplit::kEigen;
  std::string gt_path;         // KITTI raw root (eigen, dense) or KITTI 2015 root (kitti)
  std::string filenames_file;  // empty: the split's default (see above)
  double kitti_focal = 0.0;    // kitti split: > 0 replaces the width table
  double kitti_baseline = 0.54;
  kitti::VelodyneDepthOptions velodyne;  // eigen split
};

// One test image: where its GT comes from.
struct TestFrame {
  std::string name;        // the list's left path (eigen, dense) or the GT PNG's name (kitti)
  std::string image_file;  // eigen: the left image (for its size)
  std::string gt_file;     // velodyne .bin (eigen) or GT PNG (kitti, dense)
  std::string calib_dir;   // eigen, dense: the date folder
};

struct TestGroundTruth {
  Image depth;             // metres, 0 = none; the size predictions are resized to
  Image disparity;         // px at this width, 0 = none; empty for eigen
  double focal_baseline = 0.0;  // f * B, px m
};

// The split's test frames, in list (or name) order. Throws InputError naming the list file
// or folder (missing, empty, malformed line, path not of the KITTI raw form).
std::vector<TestFrame> ListTestFrames(const TestSetOptions& options);

// The file the frames were listed from (list file or GT folder), for reports.
std::string TestListSource(const TestSetOptions& options);

// Loads one frame's GT; calibration files are parsed once per folder through the cache.
class GroundTruthLoader {
 public:
  explicit GroundTruthLoader(TestSetOptions options) : options_(std::move(options)) {}
  TestGroundTruth Load(const TestFrame& frame);

 private:
  struct Calibration {
    kitti::Matrix34d velo_to_image;  // eigen only
    double focal_baseline = 0.0;
  };
  const Calibration& CalibrationOf(const std::string& calib_dir);

  TestSetOptions options_;
  std::map<std::string, Calibration> calibrations_;
};

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_KITTI_TEST_SET_H_
