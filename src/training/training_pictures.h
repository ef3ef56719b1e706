#ifndef ZDEPTH_SRC_TRAINING_TRAINING_PICTURES_H_
#define ZDEPTH_SRC_TRAINING_TRAINING_PICTURES_H_

// The pictures a training run writes at every checkpoint:
//   curves.png   the loss terms of log.csv against the step (left: L_PM, L_VR, L_DS, L_DC,
//                the confidence loss and, with --loss ssim_l1, L_SSIM; right: L_total of Eq. 2, with the validation
//                total of val.csv when there is one);
//   samples.png  one row per fixed image, as the paper's confidence figure: the input, the
//                left disparity (turbo, 0 .. the image's largest value), the L_PM map
//                (grey, 0 black .. 1 white) and the confidence map (grey, 0 .. 1).

#include <string>

#include <opencv2/core.hpp>

#include "src/image/image.h"
#include "src/nn/tensor.h"
#include "src/training/csv_log.h"

namespace zdepth {

// val may be null. Throws std::runtime_error naming the file if it cannot be written.
void WriteLossCurves(const std::string& path, const CsvLog& log, const CsvLog* val);

// One picture row: input (C, H, W) in [0, 1]; disparity, lpm, confidence (H, W) planes.
cv::Mat SampleRow(const Image& input, const float* disparity_fraction, const float* lpm, const float* confidence,
                  double max_fraction);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINING_TRAINING_PICTURES_H_
