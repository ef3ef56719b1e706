#ifndef ZDEPTH_SRC_TRAINING_TRAINING_RUN_H_
#define ZDEPTH_SRC_TRAINING_TRAINING_RUN_H_

// A whole training run (build/experiments/train): data loading with prefetch and
// augmentation (src/data/), the training step (src/trainer/), the learning-rate schedule,
// progress lines, log.csv / val.csv, checkpoints with the full run state, resume, pictures
// and validation. Files under options.out:
//   checkpoints/latest.ckpt   every --save_every_steps, at the end and on SIGINT/SIGTERM
//   checkpoints/step_<s>.ckpt the run at step s, every --keep_every_steps (when > 0), kept
//   checkpoints/best.ckpt     the lowest validation L_total so far (with a validation list)
//   log.csv                   step, epoch, total, pm, vr, ds, dc, conf, lr, images_per_s,
//                             load_wait_s, skipped (every --log_every_steps and step 1)
//   val.csv                   step, total, pm, vr, ds, dc, conf of the validation pairs
//   curves.png, samples.png   at every checkpoint (src/training/training_pictures.h)
//
// Steps with a non-finite output, loss or gradient make no update and are counted
// (state.skipped_steps, log column "skipped"); --max_nonfinite_steps of them in a row end
// the run with an error, leaving the last checkpoint as it was.

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <string>

#include "src/training/run_state.h"
#include "src/training/training_options.h"

namespace zdepth {

struct TrainingRunResult {
  RunState state;
  bool interrupted = false;  // stopped by a signal (after saving)
  int signal = 0;
  double step_seconds = 0.0;       // mean wall time of a training step (this process)
  double load_wait_seconds = 0.0;  // mean time a step waited for its batch
  double comm_seconds = 0.0;       // mean time a step waited for collectives (data-parallel runs)
};

std::string LatestCheckpointPath(const std::string& out);
std::string BestCheckpointPath(const std::string& out);
std::string KeptCheckpointPath(const std::string& out, std::int64_t step);

// stop_signal: set (e.g. by a signal handler) to a signal number to save and stop after the
// current step. Progress lines go to progress. Throws InputError for bad input (files,
// options, an incompatible checkpoint) and std::runtime_error when the run fails.
TrainingRunResult RunTraining(const TrainingOptions& options, const volatile std::sig_atomic_t* stop_signal,
                              std::FILE* progress);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINING_TRAINING_RUN_H_
