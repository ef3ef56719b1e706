// Hints for the trainer (train --hints; not the paper's loss, issue 25's test of a target found
// by search): the per-image optimiser of Eq. 2 (OptimizeDisparity, src/optimize/coarse_to_fine.h,
// with optimize_disparity's defaults and its estimated range) on every pair of a training list,
// at the nets' input size and as the trainer's loader sees the pair before augmentation
// (StereoDataset::Load: area-resized to --width x --height). Watson et al. (Depth Hints, ICCV
// 2019) take their hints from SGM; these come from the paper's own objective with its discrete
// search, which reaches the thin structures a net's gradient does not (results/study/reading.md).
//
//   depth_hints --data_path data/synthetic_kitti --filenames_file results/study/lists/train_files.txt
//       --width 256 --height 128 --out results/study/depth_hints/hints.npy
//
// --source gt takes the hints from the world's dense GT instead (a control, not a search: are
// hints that hold every pole enough?): the left map the GT disparity f B / depth sampled at
// the input pixels' centres, the right one carried from it (RightFromLeft), 0 where unknown.
//
// flags -> validate -> open the list -> per pair (in parallel, one thread each): load, range,
// optimise -> write. --out is one .npy of 2N maps for N pairs: map 2n the left disparity of
// pair n, map 2n + 1 its right, in fractions of the width (the layout train --hints reads);
// --left_out the left maps alone, for scoring the hints like a net's prediction.

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "src/data/stereo_dataset.h"
#include "src/image/centre_pixel.h"
#include "src/kitti/kitti_png.h"
#include "src/training/validation.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"
#include "src/optimize/coarse_to_fine.h"
#include "src/optimize/disparity_range.h"

DEFINE_string(data_path, "", "Data root; the list's paths are relative to it (as for train).");
DEFINE_string(filenames_file, "", "The training list, '<left> <right>' per line; the hints follow its order.");
DEFINE_int32(width, 256, "Width of the pairs the optimiser sees: the nets' --input_width.");
DEFINE_int32(height, 128, "Their height: the nets' --input_height.");
DEFINE_int32(max_iterations, 25, "Ceres iterations per round and level (optimize_disparity's default).");
DEFINE_int32(max_rounds, 2, "Solves per level between L_DC tap rebuilds (optimize_disparity's default).");
DEFINE_string(source, "optimizer", "'optimizer': the per-image optimiser of Eq. 2; 'gt': the world's dense GT (a control).");
DEFINE_int32(threads, 2, "Pairs optimised at once, one thread each.");
DEFINE_string(out, "", "The .npy of the hints to write (2N x height x width), the stack train --hints reads.");
DEFINE_string(left_out, "", "Also (or only) the N left maps as a .npy, the layout of predict's disparities.npy "
                            "that narrow_foreground scores.");

namespace zdepth {
namespace {

void ValidateFlags() {
  if (FLAGS_data_path.empty() || FLAGS_filenames_file.empty() || (FLAGS_out.empty() && FLAGS_left_out.empty()))
    throw InputError("need --data_path, --filenames_file and --out or --left_out");
  if (FLAGS_width < 16 || FLAGS_height < 16) throw InputError("--width and --height must be >= 16");
  if (FLAGS_max_iterations < 0 || FLAGS_max_rounds < 1) throw InputError("--max_iterations >= 0 and --max_rounds >= 1");
  if (FLAGS_threads < 1) throw InputError("--threads must be >= 1");
  if (FLAGS_source != "optimizer" && FLAGS_source != "gt")
    throw InputError("--source must be 'optimizer' or 'gt', not '" + FLAGS_source + "'");
}

DisparityOptimizerOptions OptimizerOptions() {
  DisparityOptimizerOptions o;
  o.solve.max_iterations = FLAGS_max_iterations;
  o.solve.max_rounds = FLAGS_max_rounds;
  o.solve.num_threads = 1;  // the pairs run in parallel instead
  o.max_disparity = 1.0;    // validated here, set per pair from its estimated range
  ValidateOptimizerOptions(o);
  return o;
}

// Both views' disparities of one pair as width fractions, into maps[0] (left) and maps[1].
void HintPair(const StereoDataset& dataset, int i, DisparityOptimizerOptions options, float* maps) {
  const StereoSample s = dataset.Load(i, FLAGS_width, FLAGS_height);
  options.max_disparity = EstimateMaxDisparity(s.left, s.right, options).max_disparity;
  const DisparityFields f = OptimizeDisparity(s.left, s.right, options).fields;
  const std::size_t plane = static_cast<std::size_t>(FLAGS_width) * FLAGS_height;
  for (std::size_t k = 0; k < plane; ++k) {
    maps[k] = static_cast<float>(f.left[k] / FLAGS_width);
    maps[plane + k] = static_cast<float>(f.right[k] / FLAGS_width);
  }
}

// The GT hints of one pair: the left disparity at the centre of each input pixel, the right one
// carried from it.
void GtHintPair(const DenseGroundTruth& gt, float* maps) {
  const Image depth = kitti::ReadKittiDepthPng(gt.depth_path);
  const int w = FLAGS_width, h = FLAGS_height;
  std::vector<double> left(static_cast<std::size_t>(w) * h, 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = depth.at(0, CentrePixel(y, h, depth.height), CentrePixel(x, w, depth.width));
      if (z > 0.0f) left[static_cast<std::size_t>(y) * w + x] = gt.focal_baseline / z * w / depth.width;  // px at w
    }
  const std::vector<double> right = RightFromLeft(left, w, h);
  for (std::size_t k = 0; k < left.size(); ++k) {
    maps[k] = static_cast<float>(left[k] / w);
    maps[left.size() + k] = static_cast<float>(right[k] / w);
  }
}

int Run() {
  ValidateFlags();
  const DisparityOptimizerOptions options = OptimizerOptions();
  const StereoDataset dataset = StereoDataset::Open(FLAGS_data_path, FLAGS_filenames_file);
  const int n = dataset.size();
  if (n < 1) throw InputError("file list '" + FLAGS_filenames_file + "' has no pair");
  std::optional<std::vector<DenseGroundTruth>> gt;
  if (FLAGS_source == "gt") {
    gt = FindDenseGroundTruth(dataset);
    if (!gt) throw InputError("--source gt: not every pair of '" + FLAGS_filenames_file + "' has dense GT and calibration");
  }
  for (const std::string& file : {FLAGS_out, FLAGS_left_out}) {
    const std::filesystem::path out(file);
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  }
  kitti::NpyFloatStack hints;
  hints.count = 2 * n;
  hints.height = FLAGS_height;
  hints.width = FLAGS_width;
  hints.data.assign(static_cast<std::size_t>(hints.count) * FLAGS_height * FLAGS_width, 0.0f);
  const std::size_t pair_values = 2 * static_cast<std::size_t>(FLAGS_width) * FLAGS_height;
  const auto start = std::chrono::steady_clock::now();
  int done = 0;
  std::string error;
  omp_set_num_threads(FLAGS_threads);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    try {
      if (gt) GtHintPair((*gt)[i], hints.data.data() + i * pair_values);
      else HintPair(dataset, i, options, hints.data.data() + i * pair_values);
    } catch (const std::exception& e) {
#pragma omp critical(depth_hints_error)
      if (error.empty()) error = dataset.LeftPath(i) + ": " + e.what();
    }
#pragma omp critical(depth_hints_progress)
    {
      ++done;
      if (done % 25 == 0 || done == n) {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("depth_hints: %d/%d pairs, %.0f s, %.0f s left\n", done, n, s, s / done * (n - done));
        std::fflush(stdout);
      }
    }
  }
  if (!error.empty()) throw InputError(error);
  if (!FLAGS_out.empty()) {
    kitti::WriteNpyFloatStack(FLAGS_out, hints);
    std::printf("depth_hints: wrote %s (%d maps: left and right of %d pairs, width fractions)\n", FLAGS_out.c_str(),
                hints.count, n);
  }
  if (!FLAGS_left_out.empty()) {
    kitti::NpyFloatStack left{n, FLAGS_height, FLAGS_width, {}};
    const std::size_t plane = pair_values / 2;
    for (int i = 0; i < n; ++i) {
      const auto first = hints.data.begin() + static_cast<std::ptrdiff_t>(i * pair_values);
      left.data.insert(left.data.end(), first, first + static_cast<std::ptrdiff_t>(plane));
    }
    kitti::WriteNpyFloatStack(FLAGS_left_out, left);
    std::printf("depth_hints: wrote %s (the %d left maps)\n", FLAGS_left_out.c_str(), n);
  }
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("depth_hints --data_path ROOT --filenames_file LIST --width W --height H --out HINTS.npy");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (argc > 1) throw zdepth::InputError(std::string("unexpected argument '") + argv[1] + "'");
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "depth_hints: error: %s\n", e.what());
    return 1;
  }
}
