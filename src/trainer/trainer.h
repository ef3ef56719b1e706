#ifndef ZDEPTH_SRC_TRAINER_TRAINER_H_
#define ZDEPTH_SRC_TRAINER_TRAINER_H_

// One training step of the paper's system (Section 3, Fig. "overview"):
//   disparities = DepthNet(I_l)                      4 scales, left and right channels
//   L_total     = StereoLossForwardBackward(...)     Eq. 2, mean over the batch
//   P           = ConfidenceNet(I_l)
//   L_conf      = mean |(1 - L_PM) - P|              Eq. 9, L_PM the full-scale left-view
//                                                    patch cost: a copy, no gradient to DepthNet
//   backward through both networks, one Adam update of each (Implementation Details:
//   beta 0.9 / 0.999, learning rate 1e-4, decayed after half of the steps).
// Everything in float with the trainer's fast kernels; the losses' per-item calls run their
// rows in parallel, so a step is deterministic for a seed, whatever the thread count.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "src/distributed/communicator.h"
#include "src/distributed/gradient_buckets.h"
#include "src/losses/stereo_loss.h"
#include "src/nn/adam.h"
#include "src/nn/confidence_net.h"
#include "src/nn/depth_net.h"
#include "src/nn/learning_rate_schedule.h"
#include "src/nn/tensor.h"
#include "src/trainer/stereo_batch.h"

namespace zdepth {

struct TrainerOptions {
  nn::DepthNetConfig depth = nn::DepthNetConfig::Paper();
  nn::ConfidenceNetConfig confidence = nn::ConfidenceNetConfig::Paper();
  StereoLossOptions loss;
  double learning_rate = 1e-4;      // paper
  nn::ScheduleKind schedule = nn::ScheduleKind::kPaper;  // src/nn/learning_rate_schedule.h
  std::int64_t total_steps = 1;     // the paper's schedule decays after total_steps / 2
  double decay_factor = 0.5;        // the paper gives none; an assumption (flag)
  std::uint64_t seed = 1;           // Glorot initialisation of both networks
  bool train_confidence = true;
  // (input_height x input_width) or empty: the weight of each pixel's full-scale left L_PM
  // and L_VR (StereoLossForwardBackward's left_weight), the same for every item. Not the
  // paper's: issue 25's diagnostic of the thin structures' share in the loss.
  std::vector<float> left_weight;
  // (input_height x input_width) width fractions (0 = unknown) or empty: target_weight x the
  // L1 pull of the full-scale left disparity towards it (src/losses/disparity_target_loss.h),
  // added to L_total. Not the paper's: issue 25's capacity control.
  std::vector<float> left_target;
  double target_weight = 1.0;
  // w_H of the hint term (src/losses/hint_loss.h), added to L_total for a batch that carries
  // hints (StereoBatch::hints). Not the paper's: issue 25's Depth Hints.
  double hint_weight = 1.0;
  bool hint_mask = true;  // false: every hinted pixel supervised (HintLossForwardBackward's masked)
  // Negative control of the learning test only: ConfidenceNet's loss gradient runs with its
  // sign flipped (the depth terms have StereoLossOptions::flipped_backward).
  bool flipped_confidence_backward = false;
};

struct StepReport {
  LossTerms depth;             // mean over the batch items
  double confidence = 0.0;     // L_conf, mean over the batch items
  double hint = 0.0;           // L_H (in depth.total), mean over the items; 0 without hints
  double hinted = 0.0;         // share of the pixels the hints supervise, mean over the items
  double learning_rate = 0.0;  // of this step's update
  // A step whose network outputs, losses or gradients are not all finite makes no update
  // (neither network, neither Adam state); skip_reason says which was not finite.
  bool skipped = false;
  std::string skip_reason;
  // Data-parallel steps (Trainer::Distribute): the losses are the means over every rank's
  // items; comm_seconds is the time spent waiting for collectives (the losses' and skip
  // flags' allreduce and the gradient buckets the backward did not hide).
  double comm_seconds = 0.0;
};

class Trainer {
 public:
  explicit Trainer(const TrainerOptions& options);

  // Forward, losses, backward and one Adam update of each network; skipped (no update,
  // StepReport::skipped) if anything on the way is not finite. The batch's sides must be
  // multiples of 128. Throws std::invalid_argument for bad inputs or options.
  StepReport Step(const StereoBatch& batch);

  // Losses of the current weights on a batch, no update. Local: no collective.
  StepReport Evaluate(const StereoBatch& batch);

  // Synchronous data-parallel training over comm's ranks (issue 14): from now on every Step
  // averages the losses over the ranks (so all ranks skip the same steps), and both
  // networks' gradients in buckets of bucket_bytes that start while the backward runs
  // (src/distributed/gradient_buckets.h); every rank then applies the same Adam update.
  // Also broadcasts rank 0's weights and optimiser states, so the ranks start equal.
  // comm must outlive the trainer (Communicator::World() does).
  void Distribute(dist::Communicator* comm, std::size_t bucket_bytes);
  // Rank 0's weights and both Adam states to every rank (after a resume on rank 0).
  void BroadcastState();

  nn::DepthNet<float>& depth_net() { return depth_; }
  nn::ConfidenceNet<float>& confidence_net() { return confidence_; }
  const TrainerOptions& options() const { return options_; }
  // After Step or Evaluate: (N, 1, H, W) per-pixel L_PM of the left view, the confidence target.
  const nn::Tensor<float>& lpm_left() const { return lpm_; }

  // Both networks and both optimizers in one checkpoint (src/nn/checkpoint.h), with the
  // caller's metadata (e.g. a training run's state).
  void Save(const std::string& path, const std::string& metadata = "");
  void Load(const std::string& path, std::string* metadata = nullptr);

 private:
  StepReport Losses(const StereoBatch& batch, bool with_gradients);

  TrainerOptions options_;
  nn::DepthNet<float> depth_;
  nn::ConfidenceNet<float> confidence_;
  nn::Adam<float> depth_adam_, confidence_adam_;
  nn::Tensor<float> lpm_;  // (N, 1, H, W): per-pixel L_PM of the left view, the confidence target
  StereoLossWorkspace loss_workspace_;
  dist::Communicator* comm_ = nullptr;
  std::unique_ptr<dist::GradientBuckets> depth_buckets_, confidence_buckets_;
};

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINER_TRAINER_H_
