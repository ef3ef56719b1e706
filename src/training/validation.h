#ifndef ZDEPTH_SRC_TRAINING_VALIDATION_H_
#define ZDEPTH_SRC_TRAINING_VALIDATION_H_

// Validation of a training run on the pairs of --val_filenames_file: the training losses of
// the current weights (no augmentation, no update), averaged over every validation pair, and,
// where dense ground truth lies next to every image (KITTI layout,
// <drive>/proj_depth/groundtruth/image_02/<frame>.png, uint16 metres x 256, as the synthetic
// world writes it) with the drive's calib_cam_to_cam.txt, two depth figures per image,
// averaged over the images (the usual protocol, monodepth's evaluation script):
//   the left disparity (fraction of the width) is resized bilinearly to the GT's size and
//   multiplied by its width: d (pixels); depth z = f B / d, clipped to [1e-3, 80] m;
//   over the GT pixels with depth in (1e-3, 80) m:
//   abs_rel = mean |z - z*| / z*;
//   d1_all  = 100 * fraction with |d - d*| >= 3 px and |d - d*| >= 0.05 d*, d* = f B / z*
//             (monodepth's rule for KITTI's D1-all).
// f and B are the focal length and baseline of the colour pair (src/kitti/focal_baseline.h);
// the measures are those of src/eval/ (depth_metrics.h, d1_error.h, D1Rule::kMonodepth).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "src/data/stereo_dataset.h"
#include "src/trainer/trainer.h"

namespace zdepth {

struct ValidationResult {
  int pairs = 0;
  double total = 0.0, pm = 0.0, vr = 0.0, ds = 0.0, dc = 0.0, ssim = 0.0, conf = 0.0;  // means over the pairs
  double abs_rel = NAN, d1_all = NAN;  // NaN without ground truth
};

struct DenseGroundTruth {
  std::string depth_path;        // uint16 PNG, metres x 256
  double focal_baseline = 0.0;   // f B, pixel metres
};

// One entry per pair if every pair's left image has dense GT and calibration next to it
// (paths of the KITTI raw layout), else nothing.
std::optional<std::vector<DenseGroundTruth>> FindDenseGroundTruth(const StereoDataset& pairs);

// abs_rel and d1_all of one image: disparity (H, W) fractions of the width at any size,
// depth_gt at the image's size (0 = unknown). Returns false if no GT pixel is in range.
bool DepthFigures(const Image& disparity_fraction, const Image& depth_gt, double focal_baseline, double* abs_rel,
                  double* d1_all);

// Evaluates in batches of batch_size (the last one may be smaller). Throws InputError for an
// unreadable image or GT file.
ValidationResult Validate(Trainer* trainer, const StereoDataset& pairs, int batch_size, int width, int height,
                          const std::vector<DenseGroundTruth>* ground_truth);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINING_VALIDATION_H_
