#ifndef ZDEPTH_SRC_TRAINING_RUN_STATE_H_
#define ZDEPTH_SRC_TRAINING_RUN_STATE_H_

// The state of a training run beyond the networks and Adam (which the checkpoint's sections
// hold): the step, the data loader's position (which, with the seed, is also the state of
// every random draw: shuffles and augmentation are counter-based, src/data/epoch_order.h),
// the non-finite step counters and the best validation loss so far; and the run-defining
// options. Stored as the checkpoint's metadata text (src/nn/checkpoint.h), one "key=value"
// per line:
//   format=zdepth-training-run 1
//   state.step=..., state.epoch=..., state.batch=..., state.skipped_steps=...,
//   state.consecutive_skipped=..., state.best_val_loss=..., state.best_step=...
//   option.<name>=<value> for every entry of RunDefiningOptions
//   kernel.<pass> <shape>=<kernel> for every convolution kernel the run computed with
//     (src/nn/conv_kernel_choice.h: KernelChoices::Snapshot at the save; --resume installs
//     them, so the resumed run computes with the same kernels; records from before issue 28
//     have none)

#include <cstdint>
#include <limits>
#include <map>
#include <string>

#include "src/data/epoch_order.h"

namespace zdepth {

struct RunState {
  std::int64_t step = 0;  // training steps done (skipped ones included)
  LoaderState loader;     // the next batch to train on
  std::int64_t skipped_steps = 0;
  std::int64_t consecutive_skipped = 0;
  double best_val_loss = std::numeric_limits<double>::infinity();
  std::int64_t best_step = -1;  // -1: no validation yet
};

struct RunRecord {
  std::map<std::string, std::string> options;
  RunState state;
  std::map<std::string, std::string> kernels;  // KernelKey -> ConvKernelName
};

std::string EncodeRunRecord(const RunRecord& record);

// Throws InputError naming `source` (the checkpoint) and the key for text that is not a
// training-run record (e.g. a checkpoint without one), a missing key or a malformed number.
RunRecord DecodeRunRecord(const std::string& text, const std::string& source);

// Empty if every key of `current` has the same value in `stored` (and no key is missing),
// else "checkpoint '<source>' was made with --<key> <stored>, this run has --<key> <current>"
// for the first difference.
std::string CompareRunOptions(const std::map<std::string, std::string>& stored,
                              const std::map<std::string, std::string>& current, const std::string& source);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINING_RUN_STATE_H_
