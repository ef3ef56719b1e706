// Runs a trained DepthNet (and ConfidenceNet) on images and writes monodepth's test outputs
// (issue 11), so existing evaluation scripts (and build/experiments/evaluate_kitti) read them:
//   disparities.npy     (N, H, W) float32, left disparity as a fraction of the width, at the
//                       network's input size (monodepth's test output)
//   disparities_pp.npy  the same after monodepth's post-processing (src/inference/)
//   confidences.npy     (N, H, W) float32 in [0, 1] (if the run trained ConfidenceNet)
//   pm_confidences.npy  (N, H, W) float32, 1 - L_PM per pixel with the right image (list
//                       mode): the stereo quantity ConfidenceNet learns (Eq. 8-9)
//   depths.npy          (N, H, W) float32 metres, with --focal/--baseline or --kitti_calibration
//   <name>_disp.png, <name>_conf.png (and <name>_depth.png, KITTI uint16) per image
//
//   build/experiments/predict --checkpoint RUN/checkpoints/best.ckpt --data_path D --filenames_file F --out DIR
//   build/experiments/predict --checkpoint C --image a.png b.png --out DIR
//
// flags -> validate -> load the networks -> per batch: load, resize, predict -> write.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <omp.h>
#include <opencv2/imgcodecs.hpp>

#include "src/data/stereo_dataset.h"
#include "src/image/pyramid.h"
#include "src/inference/patch_matching_confidence.h"
#include "src/inference/predictor.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/kitti/npy.h"
#include "src/losses/paper_loss.h"
#include "src/viz/colour_maps.h"

DEFINE_string(checkpoint, "", "A training checkpoint (RUN/checkpoints/latest.ckpt or best.ckpt).");
DEFINE_string(data_path, "", "Data root of --filenames_file.");
DEFINE_string(filenames_file, "", "Images to predict: monodepth's list; the left image of each line is used.");
DEFINE_string(image, "", "Images to predict instead of a list: --image A.png [B.png ...] (or comma-separated).");
DEFINE_string(out, "", "Output folder (created).");
DEFINE_int32(batch_size, 4, "Images per forward pass (each with its mirror image).");
DEFINE_double(focal, 0.0, "Focal length in pixels of the original image, for depths.npy (with --baseline).");
DEFINE_double(baseline, 0.0, "Stereo baseline in metres, for depths.npy (with --focal).");
DEFINE_bool(kitti_calibration, false, "Depth from each frame's KITTI calibration (<data_path>/<date>/"
                                      "calib_cam_to_cam.txt, focal and baseline as the Eigen-split evaluation).");
DEFINE_bool(pm_confidence, true, "List mode: also write pm_confidences.npy, 1 - L_PM of each left pixel computed "
                                  "with the right image and the predicted disparity (the ConfidenceNet target).");
DEFINE_bool(pictures, true, "Write the per-image PNGs.");
DEFINE_int32(threads, 2, "OpenMP threads.");

namespace zdepth {
namespace {

struct Input {
  std::string path;      // the image file
  std::string relative;  // as listed (list mode), for the KITTI calibration
  std::string name;      // output name stem
  std::string right;     // the right image (list mode), for pm_confidences.npy
};

std::vector<Input> CollectInputs(int argc, char** argv) {
  std::vector<Input> inputs;
  const bool list = !FLAGS_filenames_file.empty();
  std::vector<std::string> images;
  if (!FLAGS_image.empty()) {
    std::stringstream in(FLAGS_image);
    std::string item;
    while (std::getline(in, item, ','))
      if (!item.empty()) images.push_back(item);
  }
  for (int i = 1; i < argc; ++i) images.push_back(argv[i]);  // --image A.png B.png: B.png stays positional
  if (list == !images.empty())
    throw InputError(list ? "give either --filenames_file or --image, not both"
                          : "nothing to predict: give --data_path D --filenames_file F, or --image A.png ...");
  if (list) {
    const StereoDataset d = StereoDataset::Open(FLAGS_data_path, FLAGS_filenames_file);
    for (int i = 0; i < d.size(); ++i) inputs.push_back({d.LeftPath(i), d.entry(i).left, "", d.RightPath(i)});
  } else {
    for (const std::string& p : images) {
      if (!std::filesystem::is_regular_file(p)) throw InputError("image '" + p + "' does not exist");
      inputs.push_back({p, "", "", ""});
    }
  }
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    char prefix[32];
    std::snprintf(prefix, sizeof(prefix), "%06zu_", i);
    inputs[i].name = prefix + std::filesystem::path(inputs[i].path).stem().string();
  }
  return inputs;
}

void Validate(const std::vector<Input>& inputs) {
  if (FLAGS_checkpoint.empty()) throw InputError("--checkpoint is required");
  if (FLAGS_out.empty()) throw InputError("--out is required");
  if (FLAGS_batch_size < 1) throw InputError("--batch_size must be >= 1, got " + std::to_string(FLAGS_batch_size));
  if (FLAGS_threads < 1) throw InputError("--threads must be >= 1, got " + std::to_string(FLAGS_threads));
  const bool given = FLAGS_focal != 0.0 || FLAGS_baseline != 0.0;
  if (given && !(FLAGS_focal > 0.0 && FLAGS_baseline > 0.0 && std::isfinite(FLAGS_focal) && std::isfinite(FLAGS_baseline)))
    throw InputError("--focal and --baseline must both be given and > 0 (got " + std::to_string(FLAGS_focal) + ", " +
                     std::to_string(FLAGS_baseline) + ")");
  if (given && FLAGS_kitti_calibration) throw InputError("give --focal/--baseline or --kitti_calibration, not both");
  if (FLAGS_kitti_calibration)
    for (const Input& in : inputs)
      if (in.relative.empty()) throw InputError("--kitti_calibration needs --data_path and --filenames_file");
}

// f * B of an input (focal in pixels of its original image), or 0 without depth output.
double FocalTimesBaseline(const Input& in) {
  if (FLAGS_focal > 0.0) return FLAGS_focal * FLAGS_baseline;
  if (!FLAGS_kitti_calibration) return 0.0;
  kitti::KittiRawFrame frame;
  try {
    frame = kitti::ParseKittiRawPath(in.relative);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--kitti_calibration: ") + e.what());
  }
  const std::string calib =
      kitti::ResolveDataPath(FLAGS_data_path, kitti::CalibrationDir(frame) + "/" + kitti::kCamToCamFileName);
  const kitti::FocalBaseline fb = kitti::FocalLengthBaseline(kitti::CalibrationFile::Read(calib), frame.camera);
  return fb.focal * fb.baseline;
}

// The full-scale patch size and ZNCC regularisation the run trained with (its record).
int FullScalePatchSize(const Predictor& predictor) {
  const auto it = predictor.record().options.find("patch_sizes");
  if (it == predictor.record().options.end()) throw InputError("--checkpoint: the run record has no patch_sizes");
  return std::stoi(it->second.substr(0, it->second.find(',')));
}

void WritePng(const std::string& path, const cv::Mat& picture) {
  if (!cv::imwrite(path, picture)) throw std::runtime_error("cannot write '" + path + "'");
}

int Run(int argc, char** argv) {
  const std::vector<Input> inputs = CollectInputs(argc, argv);
  Validate(inputs);
  omp_set_num_threads(FLAGS_threads);
  Predictor predictor(FLAGS_checkpoint);
  const int w = predictor.input_width(), h = predictor.input_height();
  std::printf("predict: %zu images, %s net at %dx%d, from '%s'\n", inputs.size(),
              NetworkSizeName(predictor.net()).c_str(), w, h, FLAGS_checkpoint.c_str());
  std::filesystem::create_directories(FLAGS_out);
  const double max_fraction = DepthConfigFor(predictor.net()).disparity_scale;
  const bool depth = FLAGS_focal > 0.0 || FLAGS_kitti_calibration;
  const bool pm_confidence = FLAGS_pm_confidence && !FLAGS_filenames_file.empty();
  const int patch_size = pm_confidence ? FullScalePatchSize(predictor) : 0;
  const double zncc_epsilon = StereoLossOptions{}.zncc_epsilon;
  std::vector<Image> disparities, pps, confidences, depths, pm_confidences;
  double network_seconds = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t first = 0; first < inputs.size(); first += FLAGS_batch_size) {
    const std::size_t n = std::min<std::size_t>(FLAGS_batch_size, inputs.size() - first);
    std::vector<Image> images;
    std::vector<int> full_widths;
    for (std::size_t i = first; i < first + n; ++i) {
      const Image full = LoadImageFile(inputs[i].path, "image");
      full_widths.push_back(full.width);
      images.push_back(ResizeArea(full, w, h));
    }
    std::vector<const Image*> pointers;
    for (const Image& im : images) pointers.push_back(&im);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<Prediction> predictions = predictor.Predict(pointers);
    network_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t k = 0; k < n; ++k) {
      const Input& in = inputs[first + k];
      Prediction& p = predictions[k];
      if (FLAGS_pictures) {
        WritePng(FLAGS_out + "/" + in.name + "_disp.png", ColourDisparity(p.disparity, max_fraction));
        if (predictor.has_confidence()) WritePng(FLAGS_out + "/" + in.name + "_conf.png", ColourDisparity(p.confidence, 1.0));
      }
      if (depth) {
        // Depth = f B / (fraction x original width): the fraction is resolution-independent.
        const double fb = FocalTimesBaseline(in);
        Image z(w, h, 1);
        for (std::size_t i = 0; i < z.data.size(); ++i)
          z.data[i] = p.disparity.data[i] > 0.0f ? static_cast<float>(fb / (p.disparity.data[i] * full_widths[k])) : 0.0f;
        if (FLAGS_pictures) kitti::WriteKittiDepthPng(FLAGS_out + "/" + in.name + "_depth.png", z);
        depths.push_back(std::move(z));
      }
      if (pm_confidence) {
        const Image right = ResizeArea(LoadImageFile(in.right, "right image"), w, h);
        pm_confidences.push_back(PatchMatchingConfidence(images[k], right, p.disparity, patch_size, zncc_epsilon));
      }
      disparities.push_back(std::move(p.disparity));
      pps.push_back(std::move(p.disparity_pp));
      if (predictor.has_confidence()) confidences.push_back(std::move(p.confidence));
    }
    std::printf("  %zu / %zu images\n", first + n, inputs.size());
    std::fflush(stdout);
  }
  const double total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  kitti::WriteNpyFloatStack(FLAGS_out + "/disparities.npy", kitti::StackImages(disparities));
  kitti::WriteNpyFloatStack(FLAGS_out + "/disparities_pp.npy", kitti::StackImages(pps));
  std::string written = "disparities.npy, disparities_pp.npy";
  if (predictor.has_confidence()) {
    kitti::WriteNpyFloatStack(FLAGS_out + "/confidences.npy", kitti::StackImages(confidences));
    written += ", confidences.npy";
  }
  if (pm_confidence) {
    kitti::WriteNpyFloatStack(FLAGS_out + "/pm_confidences.npy", kitti::StackImages(pm_confidences));
    written += ", pm_confidences.npy";
  }
  if (depth) {
    kitti::WriteNpyFloatStack(FLAGS_out + "/depths.npy", kitti::StackImages(depths));
    written += ", depths.npy";
  }
  std::printf("predict: %.2f images/s (networks, image + mirror), %.2f images/s with loading and writing\n",
              inputs.size() / std::max(network_seconds, 1e-9), inputs.size() / std::max(total_seconds, 1e-9));
  std::printf("predict: wrote %s (%zu x %d x %d) to %s\n", written.c_str(), inputs.size(), h, w, FLAGS_out.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("Predicts disparity (and confidence) with a training checkpoint; monodepth's output format.");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    return zdepth::Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "predict: error: %s\n", e.what());
  }
  return 1;
}
