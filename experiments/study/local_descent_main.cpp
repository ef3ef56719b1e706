// Is a net's prediction a local minimum of Eq. 2 that misses the thin structures? Local
// descent of the paper's objective (RefineDisparity, src/optimize/coarse_to_fine.h: level 0
// only, Ceres, no discrete search) on frames of the world with dense GT, from four states:
//
//   net               the net's prediction (predict's disparities.npy), resampled to the pair
//   net_descended     net after local descent
//   pasted            net with the GT pasted on its narrow-foreground pixels (the poles,
//                     trunks and far cars of src/eval/narrow_foreground.h), nothing else
//   pasted_descended  pasted after the same descent
//
// If the descent from net leaves the poles out while the descent from pasted keeps them at a
// lower objective, the net sits in a basin of Eq. 2 that does not hold the poles, and a
// gradient step on the same loss (which is what training takes) is not drawn to them.
//
//   local_descent --split kitti --gt_path data/synthetic_kitti/kitti2015
//       --filenames_file results/study/lists/kitti2015_files.txt
//       --predictions results/study/predictions/zncc_s1/kitti2015/disparities.npy
//       --width 256 --height 128 --out results/study/local_descent/zncc_s1
//
// flags -> validate -> per frame: load, resample, paste, descend -> report:
// <out>/<state>/{test,kitti2015}/disparities.npy (width fractions at the pair's size, the
// layout narrow_foreground reads), objective.csv (Eq. 2 and its terms per frame and state) and summary.md
// (their means, and the paired difference pasted_descended - net_descended with its
// bootstrap interval over frames).

#include <omp.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "experiments/study/paired_bootstrap.h"
#include "src/eval/kitti_evaluation.h"
#include "src/eval/kitti_test_set.h"
#include "src/image/centre_pixel.h"
#include "src/image/pyramid.h"
#include "src/eval/narrow_foreground.h"
#include "src/io/file_bytes.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"
#include "src/kitti/file_list.h"
#include "src/optimize/coarse_to_fine.h"

DEFINE_string(split, "kitti", "kitti: the world's KITTI 2015 frames and disp_noc_0; dense: its raw frames' dense GT.");
DEFINE_string(gt_path, "", "The world's kitti2015 folder (kitti) or root (dense), as for narrow_foreground; the "
                           "list's images are read under it.");
DEFINE_string(filenames_file, "", "monodepth list the net predicted, '<left> <right>' per line.");
DEFINE_string(predictions, "", "The net's disparities.npy on that list (N x H x W, fractions of the width).");
DEFINE_int32(width, 256, "Width of the pair the descent runs on (area-resampled); the net's input width.");
DEFINE_int32(height, 128, "Its height: the net's input height, the geometry the trainer's loss sees "
                          "(0: the aspect ratio of the frame, as optimize_disparity --scale).");
DEFINE_int32(patch_size, 5, "ZNCC patch of L_PM at full scale; the trainer's.");
DEFINE_double(w_p, 0.5, "w_p of Eq. 2 (the paper's; 0 for the l1 loss's objective).");
DEFINE_double(w_v, 1.0, "w_v of Eq. 2.");
DEFINE_double(w_d, 0.1, "w_d of Eq. 2.");
DEFINE_double(w_c, 1.0, "w_c of Eq. 2.");
DEFINE_int32(max_iterations, 100, "L-BFGS iterations per round (0: score the states, no descent).");
DEFINE_int32(max_rounds, 3, "Rounds per descent, separated by re-picking the L_DC taps.");
DEFINE_double(max_disparity, 0.3, "Clamp of the descent, a fraction of the width: the nets' sigmoid scale.");
DEFINE_int32(offset, 25, "Narrow foreground's o, px at the GT's width (src/eval/narrow_foreground.h).");
DEFINE_double(ratio, 1.5, "Narrow foreground's r.");
DEFINE_int32(threads, 2, "Threads for the Ceres evaluations.");
DEFINE_string(out, "", "Output folder.");
DEFINE_string(weights_out, "", "Also write train --appearance_weights: per frame 1 on the pair's pixels and "
                               "--thin_weight on those pasted with the GT (a stack; one frame for a one-frame fit).");
DEFINE_double(thin_weight, 100.0, "The weight of the narrow-foreground pixels in --weights_out.");
DEFINE_string(gt_out, "", "Also write train --target_disparity: per frame the GT at the pair's size (each pixel "
                          "the full GT pixel at its centre), width fractions, 0 = unknown (a stack).");

namespace zdepth {
namespace {

const std::array<const char*, 4> kStates = {"net", "net_descended", "pasted", "pasted_descended"};
const std::array<const char*, kTermKinds> kTermNames = {"pm", "vr", "ds", "dc"};

struct FrameResult {
  std::string name;
  std::size_t pasted_pixels = 0;  // level pixels set to the GT
  std::array<PaperObjective, 4> objective;
  std::array<Image, 4> disparity;  // width fractions
  Image weights;                   // 1, or --thin_weight where pasted
  Image gt;                        // the GT at the pair's size, width fractions
  double seconds = 0.0;
};

void Validate() {
  if (FLAGS_gt_path.empty() || FLAGS_filenames_file.empty() || FLAGS_predictions.empty() || FLAGS_out.empty()) {
    throw InputError("need --gt_path, --filenames_file, --predictions and --out");
  }
  if (FLAGS_width < 16 || (FLAGS_height != 0 && FLAGS_height < 16)) {
    throw InputError("--width must be >= 16, --height 0 or >= 16");
  }
  if (FLAGS_max_iterations < 0 || FLAGS_max_rounds < 1) throw InputError("--max_iterations >= 0 and --max_rounds >= 1");
  if (!(FLAGS_max_disparity > 0.0 && FLAGS_max_disparity <= 1.0)) throw InputError("--max_disparity must be in (0, 1]");
  if (FLAGS_threads < 1) throw InputError("--threads must be >= 1");
  if (!(FLAGS_thin_weight >= 0.0) || !std::isfinite(FLAGS_thin_weight)) throw InputError("--thin_weight must be >= 0");
}

DisparityOptimizerOptions DescentOptions(int width) {
  DisparityOptimizerOptions o;  // the optimiser's surrogate
  o.weights = LossWeights{FLAGS_w_p, FLAGS_w_v, FLAGS_w_d, FLAGS_w_c};
  o.patch_sizes = {FLAGS_patch_size};
  o.max_disparity = FLAGS_max_disparity * width;
  o.solve.max_iterations = FLAGS_max_iterations;
  o.solve.max_rounds = FLAGS_max_rounds;
  o.solve.num_threads = FLAGS_threads;
  try {
    ValidateOptimizerOptions(o);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  return o;
}

std::vector<double> ToField(const Image& px) { return std::vector<double>(px.data.begin(), px.data.end()); }

Image GtAtLevel(const Image& gt, int width, int height) {
  Image out(width, height, 1, 0.0f);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      out.at(0, y, x) = gt.at(0, CentrePixel(y, height, gt.height), CentrePixel(x, width, gt.width)) / gt.width;
  return out;
}

// The GT (full size, px) on the narrow-foreground pixels, each level pixel reading the full
// pixel at its centre (CentrePixel).
// weights: 1, and --thin_weight where pasted.
std::size_t PasteNarrowForeground(const Image& gt, const NarrowForeground& narrow, int width, int height,
                                  std::vector<double>* left, Image* weights) {
  *weights = Image(width, height, 1, 1.0f);
  std::size_t pasted = 0;
  const double to_level = static_cast<double>(width) / gt.width;
  for (int y = 0; y < height; ++y) {
    const int Y = CentrePixel(y, height, gt.height);
    for (int x = 0; x < width; ++x) {
      const int X = CentrePixel(x, width, gt.width);
      if (!narrow.mask[static_cast<std::size_t>(Y) * gt.width + X]) continue;
      (*left)[static_cast<std::size_t>(y) * width + x] = to_level * gt.at(0, Y, X);
      weights->at(0, y, x) = static_cast<float>(FLAGS_thin_weight);
      ++pasted;
    }
  }
  return pasted;
}

Image AsFractions(const std::vector<double>& field, int width, int height) {
  Image out = FieldToImage(field, width, height);
  for (float& v : out.data) v /= static_cast<float>(width);
  return out;
}

// gt: the frame's dense GT disparity, px at its full width.
FrameResult DescendFrame(const kitti::StereoListEntry& entry, const std::string& name, const Image& gt,
                         const Image& prediction) {
  const auto start = std::chrono::steady_clock::now();
  StereoPairOptions po;
  po.left_path = FLAGS_gt_path + "/" + entry.left;
  po.right_path = FLAGS_gt_path + "/" + entry.right;
  const StereoPair full = LoadStereoPair(po);
  if (full.left.width != gt.width || full.left.height != gt.height) {
    throw InputError("'" + po.left_path + "' is not the size of its GT");
  }
  const int w = FLAGS_width;
  const int h = FLAGS_height > 0 ? FLAGS_height
                                 : static_cast<int>(std::lround(static_cast<double>(w) * gt.height / gt.width));
  StereoPair pair;  // the trainer's resampling (src/data/stereo_dataset.cpp)
  pair.left = ResizeArea(full.left, w, h);
  pair.right = ResizeArea(full.right, w, h);
  const DisparityOptimizerOptions options = DescentOptions(w);

  FrameResult r;
  r.name = name;
  DisparityFields net(w, h);
  net.left = ToField(DisparityInPixels(prediction, w, h));
  net.right = RightFromLeft(net.left, w, h);
  DisparityFields pasted = net;
  const NarrowForeground narrow = FindNarrowForeground(gt, NarrowForegroundOptions{FLAGS_offset, FLAGS_ratio});
  r.pasted_pixels = PasteNarrowForeground(gt, narrow, w, h, &pasted.left, &r.weights);
  r.gt = GtAtLevel(gt, w, h);
  pasted.right = RightFromLeft(pasted.left, w, h);

  for (int s : {0, 2}) {
    const DisparityFields& initial = s == 0 ? net : pasted;
    const DisparityOptimizerResult descent = RefineDisparity(pair.left, pair.right, options, initial);
    const LevelReport& level = descent.levels[0];
    r.objective[s] = level.after_search;
    r.objective[s + 1] = level.refined ? level.solve.after : level.after_search;
    r.disparity[s] = AsFractions(initial.left, w, h);
    r.disparity[s + 1] = AsFractions(descent.fields.left, w, h);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string Fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

void WriteResults(const std::vector<FrameResult>& frames, const std::string& set) {
  std::string csv = "image,name,state,pasted_pixels,total,pm,vr,ds,dc\n";
  for (std::size_t i = 0; i < frames.size(); ++i)
    for (std::size_t s = 0; s < kStates.size(); ++s) {
      const PaperObjective& o = frames[i].objective[s];
      csv += std::to_string(i) + "," + frames[i].name + "," + kStates[s] + "," +
             std::to_string(frames[i].pasted_pixels) + "," + Fixed(o.total, 8);
      for (double t : o.term) csv += "," + Fixed(t, 8);
      csv += "\n";
    }
  WriteFileBytes(FLAGS_out + "/objective.csv", "objectives", csv);
  for (std::size_t s = 0; s < kStates.size(); ++s) {
    std::vector<Image> images;
    for (const FrameResult& f : frames) images.push_back(f.disparity[s]);
    const std::string dir = FLAGS_out + "/" + kStates[s] + "/" + set;
    std::filesystem::create_directories(dir);
    kitti::WriteNpyFloatStack(dir + "/disparities.npy", kitti::StackImages(images));
  }

  std::ostringstream md;
  std::size_t pasted = 0;
  double seconds = 0.0;
  for (const FrameResult& f : frames) pasted += f.pasted_pixels, seconds += f.seconds;
  md << "Local descent of Eq. 2 (w_p " << FLAGS_w_p << ", w_v " << FLAGS_w_v << ", w_d " << FLAGS_w_d << ", w_c "
     << FLAGS_w_c << ", L_PM patch " << FLAGS_patch_size << ", the optimiser's "
     << "Charbonnier surrogate; L-BFGS " << FLAGS_max_iterations << " iterations x " << FLAGS_max_rounds
     << " rounds, no discrete search) at " << frames.front().disparity[0].width << " x "
     << frames.front().disparity[0].height << " px on the " << frames.size() << " frames of `" << FLAGS_filenames_file
     << "`, from `" << FLAGS_predictions << "`; `pasted` sets " << pasted
     << " pixels (the GT's narrow foreground) to the GT. " << Fixed(seconds, 0) << " s.\n\n"
     << "| state | L_total | L_PM | L_VR | L_DS | L_DC |\n|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t s = 0; s < kStates.size(); ++s) {
    double total = 0.0;
    std::array<double, kTermKinds> term{};
    for (const FrameResult& f : frames) {
      total += f.objective[s].total;
      for (int k = 0; k < kTermKinds; ++k) term[k] += f.objective[s].term[k];
    }
    const double n = static_cast<double>(frames.size());
    md << "| " << kStates[s] << " | " << Fixed(total / n, 5);
    for (int k = 0; k < kTermKinds; ++k) md << " | " << Fixed(term[k] / n, 5);
    md << " |\n";
  }
  std::vector<double> d;
  for (const FrameResult& f : frames) d.push_back(f.objective[3].total - f.objective[1].total);
  md << "\npasted_descended - net_descended, L_total: ";
  if (frames.size() == 1) {
    md << Fixed(d[0], 6) << " (one frame: no interval).\n";
  } else {
    const PairedComparison c = PairedBootstrap({d}, /*lower_is_better=*/true);
    md << Fixed(c.mean, 6) << " [" << Fixed(c.lo, 6) << ", " << Fixed(c.hi, 6)
       << "] (bootstrap 95 % over frames); lower in " << Fixed(100.0 * c.share_a_better, 0)
       << " % of the frames: " << Verdict(c, true) << ".\n";
  }
  WriteFileBytes(FLAGS_out + "/summary.md", "summary", md.str());
  std::printf("%s", md.str().c_str());
}

int Run() {
  Validate();
  omp_set_num_threads(FLAGS_threads);
  TestSetOptions test_set;
  test_set.split = ParseEvalSplit(FLAGS_split);
  if (test_set.split == EvalSplit::kEigen) throw InputError("--split eigen has sparse GT; use dense or kitti");
  test_set.gt_path = FLAGS_gt_path;
  test_set.filenames_file = FLAGS_filenames_file;
  const std::vector<TestFrame> test_frames = ListTestFrames(test_set);
  const std::vector<kitti::StereoListEntry> list = kitti::ReadStereoList(FLAGS_filenames_file);
  if (list.empty() || list.size() != test_frames.size()) {
    throw InputError("file list '" + FLAGS_filenames_file + "' has no pair");
  }
  if (!std::filesystem::exists(FLAGS_predictions)) throw InputError("predictions '" + FLAGS_predictions + "': no such file");
  const kitti::NpyFloatStack predictions = kitti::ReadNpyFloatStack(FLAGS_predictions);
  if (static_cast<std::size_t>(predictions.count) != list.size()) {
    throw InputError("'" + FLAGS_predictions + "' has " + std::to_string(predictions.count) + " images, the list " +
                     std::to_string(list.size()));
  }
  CheckStackFinite(predictions, "predictions", FLAGS_predictions);
  std::filesystem::create_directories(FLAGS_out);
  GroundTruthLoader loader(test_set);
  std::vector<FrameResult> frames;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const TestGroundTruth gt = loader.Load(test_frames[i]);
    frames.push_back(DescendFrame(list[i], test_frames[i].name, gt.disparity, predictions.Slice(static_cast<int>(i))));
    const FrameResult& f = frames.back();
    std::printf("[%zu/%zu] %s: L_total net %.5f -> %.5f, pasted (%zu px) %.5f -> %.5f (%.1f s)\n", i + 1,
                list.size(), f.name.c_str(), f.objective[0].total, f.objective[1].total, f.pasted_pixels,
                f.objective[2].total, f.objective[3].total, f.seconds);
    std::fflush(stdout);
  }
  const std::string set = test_set.split == EvalSplit::kDense ? "test" : "kitti2015";
  WriteResults(frames, set);
  if (!FLAGS_weights_out.empty()) {
    std::vector<Image> weights;
    for (const FrameResult& f : frames) weights.push_back(f.weights);
    kitti::WriteNpyFloatStack(FLAGS_weights_out, kitti::StackImages(weights));
    std::printf("local_descent: wrote the appearance weights %s\n", FLAGS_weights_out.c_str());
  }
  if (!FLAGS_gt_out.empty()) {
    std::vector<Image> gts;
    for (const FrameResult& f : frames) gts.push_back(f.gt);
    kitti::WriteNpyFloatStack(FLAGS_gt_out, kitti::StackImages(gts));
    std::printf("local_descent: wrote the GT at the pair's size %s\n", FLAGS_gt_out.c_str());
  }
  std::printf("local_descent: wrote objective.csv, summary.md and %s/<state>/%s/disparities.npy\n",
              FLAGS_out.c_str(), set.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("local_descent --split kitti --gt_path WORLD/kitti2015 --filenames_file LIST --predictions NPY --out DIR");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (argc > 1) throw zdepth::InputError(std::string("unexpected argument '") + argv[1] + "'");
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "local_descent: error: %s\n", e.what());
    return 1;
  }
}
