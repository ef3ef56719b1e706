#ifndef ZDEPTH_SRC_TRAINING_TRAINING_OPTIONS_H_
#define ZDEPTH_SRC_TRAINING_TRAINING_OPTIONS_H_

// Everything that defines a training run (the flags of build/experiments/train, named as
// monodepth's where it has them), its validation, and the record stored in every checkpoint
// so that --resume can refuse a run whose options differ.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "src/losses/stereo_loss.h"
#include "src/nn/conv_precision.h"
#include "src/nn/learning_rate_schedule.h"
#include "src/nn/network_config.h"
#include "src/trainer/trainer.h"

namespace zdepth {

// paper: the published channel counts; half: every channel count halved; quarter: every one
// quartered; tiny: for tests.
enum class NetworkSize { kPaper, kHalf, kQuarter, kTiny };
std::string NetworkSizeName(NetworkSize size);
bool ParseNetworkSize(const std::string& name, NetworkSize* size);
nn::DepthNetConfig DepthConfigFor(NetworkSize size);
nn::ConfidenceNetConfig ConfidenceConfigFor(NetworkSize size);

// zncc: Eq. 2 as published; l1: Eq. 2 with w_p = 0 (the appearance term is L_VR alone);
// ssim_l1: Godard et al.'s 0.85 L_SSIM + 0.15 L_VR in place of w_p L_PM + w_v L_VR
// (AppearanceLoss::kSsimL1, src/losses/paper_loss.h).
enum class AppearanceChoice { kZncc, kL1, kSsimL1 };
std::string AppearanceChoiceName(AppearanceChoice choice);
bool ParseAppearanceChoice(const std::string& name, AppearanceChoice* choice);

struct TrainingOptions {
  // Data and size.
  std::string data_path;
  std::string filenames_file;
  std::string val_filenames_file;  // empty: no validation
  int input_height = 256, input_width = 512;
  int batch_size = 4;  // per rank: the global batch is batch_size x ranks
  int num_epochs = 50;
  std::int64_t max_steps = -1;  // >= 0 overrides num_epochs; 0 saves the initial weights
  // Optimisation.
  double learning_rate = 1e-4;
  nn::ScheduleKind lr_schedule = nn::ScheduleKind::kPaper;
  double decay_factor = 0.5;
  // Loss.
  AppearanceChoice loss = AppearanceChoice::kZncc;
  StereoLossOptions loss_options;
  // .npy of one input_height x input_width map, or empty: a weight >= 0 per pixel of the
  // full-scale left L_PM and L_VR (TrainerOptions::left_weight). A diagnostic, not the
  // paper's; needs augment = false, since a flip would move the weighted pixels.
  std::string appearance_weights;
  // .npy of one input_height x input_width map of width fractions (0 = unknown), or empty:
  // target_weight x the L1 pull of the full-scale left disparity towards it
  // (src/losses/disparity_target_loss.h). Not the paper's: issue 25's capacity control; needs
  // augment = false.
  std::string target_disparity;
  double target_weight = 1.0;
  // .npy of 2 x (training pairs) input_height x input_width maps (map 2n the left hint of pair
  // n, 2n + 1 its right; width fractions, 0 = none), or empty: hint_weight x the Depth Hints
  // term (src/losses/hint_loss.h), the hints following the flips. Not the paper's: issue 25's
  // test of a target found by search (experiments/study/depth_hints_main.cpp writes them).
  std::string hints;
  double hint_weight = 1.0;
  // false: the hints supervise every pixel they give, not only where they explain the views
  // better (a supervised control; hint_loss.h's masked).
  bool hint_mask = true;
  // Networks.
  NetworkSize net = NetworkSize::kPaper;
  bool train_confidence = true;
  // The convolutions' operands (src/nn/conv_precision.h); weights, losses and Adam stay float.
  nn::ConvPrecision precision = nn::ConvPrecision::kFp32;
  // Run control.
  std::uint64_t seed = 1;
  std::string out;
  bool resume = false;
  std::int64_t save_every_steps = 1000;
  // 0: none; N: also checkpoints/step_<s>.ckpt at every step s divisible by N, never
  // overwritten (to evaluate a run at several budgets). Not part of the run record: it does
  // not change what is trained.
  std::int64_t keep_every_steps = 0;
  std::int64_t log_every_steps = 50;
  std::int64_t val_every_steps = 500;
  int threads = 2;
  int prefetch_batches = 2;  // 0: load synchronously
  bool augment = true;
  int max_nonfinite_steps = 10;  // this many skipped steps in a row stop the run
  int sample_images = 4;         // samples.png rows
  // Data-parallel training (issue 14; src/distributed/): the job's process count (from the
  // communicator, not a flag), the gradient bucket size and the collectives' deadline.
  int ranks = 1;
  std::size_t bucket_bytes = std::size_t{4} << 20;
  double mpi_timeout_seconds = 600.0;
};

// Empty if usable, else a message naming the flag and its bad value.
std::string ValidateTrainingOptions(const TrainingOptions& options);

// The one map of an .npy given to `flag` (--appearance_weights, --target_disparity), checked
// against the input size and for finite values >= 0 (std::invalid_argument naming the flag
// and the file otherwise).
std::vector<float> LoadInputMap(const std::string& flag, const std::string& path, int width, int height);

// The hint stack of --hints for a list of `pairs` pairs: 2 x pairs maps of width x height,
// checked as LoadInputMap's (std::invalid_argument naming the file otherwise); (pairs, 2, H, W).
std::vector<float> LoadHints(const std::string& path, int pairs, int width, int height);

// The trainer's options of a run with total_steps updates; reads the maps above.
TrainerOptions MakeTrainerOptions(const TrainingOptions& options, std::int64_t total_steps);

// The options that fix what a run computes, as key -> value text (stored in checkpoints);
// list_pairs is the number of training pairs. "batch_size" is the global batch
// (batch_size x ranks): a run may resume with another rank count that keeps it.
std::map<std::string, std::string> RunDefiningOptions(const TrainingOptions& options, int list_pairs);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINING_TRAINING_OPTIONS_H_
