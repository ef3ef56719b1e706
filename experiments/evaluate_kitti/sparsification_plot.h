#ifndef ZDEPTH_EXPERIMENTS_EVALUATE_KITTI_SPARSIFICATION_PLOT_H_
#define ZDEPTH_EXPERIMENTS_EVALUATE_KITTI_SPARSIFICATION_PLOT_H_

// sparsification.png: one panel per metric (abs_rel, rmse, a1 as the outlier rate 1 - a1)
// with the mean curves of the model's, the oracle's and the random order against the
// fraction of pixels removed, and, where the split has D1, a panel of the D1 rate of the
// most confident pixels against their density with the optimal curve
// max(0, (p - (1 - eps)) / p) (both means over images, each image with its own eps).

#include <string>

#include "src/eval/kitti_evaluation.h"

namespace zdepth {

// Throws std::runtime_error naming the file if it cannot be written.
void WriteSparsificationPlot(const std::string& path, const EvaluationSummary& summary);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_EVALUATE_KITTI_SPARSIFICATION_PLOT_H_
