#ifndef ZDEPTH_SRC_TRAINING_VALIDATION_H_
#define ZDEPTH_SRC_TRAINING_VALIDATION_H_

// Validation of a training run on the pairs of --val_filenames_file: the training losses of
// the current weights (no augmentation, no update), averaged over every validation pair.

#include <cmath>

#include "src/data/stereo_dataset.h"
#include "src/trainer/trainer.h"

namespace zdepth {

struct ValidationResult {
  int pairs = 0;
  double total = 0.0, pm = 0.0, vr = 0.0, ds = 0.0, dc = 0.0, conf = 0.0;  // means over the pairs
};

// Evaluates in batches of batch_size (the last one may be smaller). Throws InputError for an
// unreadable image.
ValidationResult ValidateLosses(Trainer* trainer, const StereoDataset& pairs, int batch_size, int width, int height);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINING_VALIDATION_H_
