#include "src/trainer/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "src/losses/confidence_loss.h"
#include "src/losses/disparity_target_loss.h"
#include "src/losses/hint_loss.h"
#include "src/nn/checkpoint.h"

namespace zdepth {

namespace {
nn::Adam<float>::Schedule Schedule(const TrainerOptions& o) {
  if (o.schedule == nn::ScheduleKind::kMonodepth) return nn::MonodepthSchedule{o.learning_rate, o.total_steps};
  return nn::HalfwayDecaySchedule{o.learning_rate, o.total_steps, o.decay_factor};
}

bool AllFinite(const float* values, std::size_t count) {
  bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite) if (count > 65536)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(count); ++i) finite = finite && std::isfinite(values[i]);
  return finite;
}
}  // namespace

Trainer::Trainer(const TrainerOptions& options)
    : options_(options),
      depth_(options.depth),
      confidence_(options.confidence),
      depth_adam_(depth_.parameter_count(), Schedule(options)),
      confidence_adam_(confidence_.parameter_count(), Schedule(options)) {
  const std::string bad = ValidateStereoLossOptions(options.loss);
  if (!bad.empty()) throw std::invalid_argument("Trainer: " + bad);
  Schedule(options)(1);  // validates the schedule's numbers
  depth_.parameters().InitGlorot(options.seed);
  confidence_.parameters().InitGlorot(options.seed + 1);
}

StepReport Trainer::Losses(const StereoBatch& batch, bool with_gradients) {
  const int n = batch.size(), h = batch.height(), w = batch.width();
  if (n < 1 || static_cast<int>(batch.pyramids.size()) != n)
    throw std::invalid_argument("Trainer: batch without items or pyramids");
  depth_.Forward(batch.left.data(), n, h, w);
  if (options_.train_confidence) confidence_.Forward(batch.left.data(), n, h, w);
  lpm_.Reshape({n, 1, h, w});
  for (int s = 0; s < nn::kDisparityScales; ++s) depth_.disparity_gradient(s).Zero();
  StepReport report;
  // The loss layers reject a non-finite disparity; diverged weights are a skipped step instead.
  for (int s = 0; s < nn::kDisparityScales; ++s)
    if (!AllFinite(depth_.disparity(s).data(), depth_.disparity(s).count())) {
      report.skipped = true;
      report.skip_reason = "DepthNet output at scale " + std::to_string(s);
      report.depth.total = report.confidence = NAN;
      return report;
    }
  const float* left_weight = options_.left_weight.empty() ? nullptr : options_.left_weight.data();
  const float* left_target = options_.left_target.empty() ? nullptr : options_.left_target.data();
  for (const std::vector<float>* map : {&options_.left_weight, &options_.left_target})
    if (!map->empty() && map->size() != lpm_.shape.image()) {
      throw std::invalid_argument("Trainer: an input map has " + std::to_string(map->size()) + " values, the input " +
                                  std::to_string(lpm_.shape.image()) + " pixels");
    }
  if (!batch.hints.empty() && batch.hints.size() != 2 * static_cast<std::size_t>(n) * lpm_.shape.image())
    throw std::invalid_argument("Trainer: the batch's hints are not 2 maps of the input size per item");
  const double per_item = 1.0 / n;
  for (int b = 0; b < n; ++b) {
    std::array<const float*, kPyramidLevels> disparity;
    std::array<float*, kPyramidLevels> grad;
    for (int s = 0; s < nn::kDisparityScales; ++s) {
      const std::size_t item = depth_.disparity(s).shape.image();
      disparity[s] = depth_.disparity(s).data() + b * item;
      grad[s] = with_gradients ? depth_.disparity_gradient(s).data() + b * item : nullptr;
    }
    const LossTerms t = StereoLossForwardBackward<float>(batch.pyramids[b], disparity, grad, per_item, options_.loss,
                                                         lpm_.data() + b * lpm_.shape.image(), &loss_workspace_,
                                                         left_weight);
    report.depth.pm += per_item * t.pm;
    report.depth.vr += per_item * t.vr;
    report.depth.ds += per_item * t.ds;
    report.depth.dc += per_item * t.dc;
    report.depth.ssim += per_item * t.ssim;
    report.depth.total += per_item * t.total;
    if (left_target != nullptr)  // the left plane of scale 0 comes first
      report.depth.total += per_item * DisparityTargetL1(disparity[0], left_target, options_.left_target.size(),
                                                         options_.target_weight, grad[0], per_item);
    if (!batch.hints.empty()) {  // both views of scale 0, as the disparity's planes
      const HintLossReport h =
          HintLossForwardBackward(batch.pyramids[b], disparity[0], batch.hints.data() + 2 * b * lpm_.shape.image(),
                                  options_.loss, options_.hint_weight, grad[0], per_item, options_.hint_mask);
      report.hint += per_item * h.loss;
      report.hinted += per_item * h.hinted_fraction;
      report.depth.total += per_item * h.loss;
    }
    for (int s = 0; s < kPyramidLevels; ++s) {
      report.depth.per_scale[s].pm += per_item * t.per_scale[s].pm;
      report.depth.per_scale[s].vr += per_item * t.per_scale[s].vr;
      report.depth.per_scale[s].ds += per_item * t.per_scale[s].ds;
      report.depth.per_scale[s].dc += per_item * t.per_scale[s].dc;
      report.depth.per_scale[s].ssim += per_item * t.per_scale[s].ssim;
    }
  }
  if (options_.train_confidence) {
    nn::Tensor<float>& g = confidence_.confidence_gradient();
    g.Zero();
    const std::size_t plane = lpm_.shape.image();
    const double sign = options_.flipped_confidence_backward ? -1.0 : 1.0;
    for (int b = 0; b < n; ++b)
      report.confidence += per_item * ConfidenceLoss(lpm_.data() + b * plane, confidence_.confidence().data() + b * plane,
                                                     plane, with_gradients ? g.data() + b * plane : nullptr, sign * per_item);
  }
  return report;
}

namespace {
// The report's numbers in a fixed order, for the ranks' sum: [0] = skipped, then the terms.
constexpr int kReportValues = 1 + 9 + 5 * kLossScales;
void PackReport(const StepReport& r, double* v) {
  int k = 0;
  v[k++] = r.skipped ? 1.0 : 0.0;
  for (double x : {r.depth.pm, r.depth.vr, r.depth.ds, r.depth.dc, r.depth.ssim, r.depth.total, r.confidence, r.hint,
                   r.hinted})
    v[k++] = r.skipped ? 0.0 : x;
  for (const ScaleLossTerms& s : r.depth.per_scale)
    for (double x : {s.pm, s.vr, s.ds, s.dc, s.ssim}) v[k++] = r.skipped ? 0.0 : x;
}
void UnpackReport(const double* v, int ranks, StepReport* r) {
  int k = 1;
  const double mean = 1.0 / ranks;
  for (double* x : {&r->depth.pm, &r->depth.vr, &r->depth.ds, &r->depth.dc, &r->depth.ssim, &r->depth.total,
                    &r->confidence, &r->hint, &r->hinted})
    *x = v[k++] * mean;
  for (ScaleLossTerms& s : r->depth.per_scale)
    for (double* x : {&s.pm, &s.vr, &s.ds, &s.dc, &s.ssim}) *x = v[k++] * mean;
}
}  // namespace

void Trainer::Distribute(dist::Communicator* comm, std::size_t bucket_bytes) {
  comm_ = comm;
  depth_buckets_ = std::make_unique<dist::GradientBuckets>(comm, &depth_.parameters(), bucket_bytes);
  if (options_.train_confidence)
    confidence_buckets_ = std::make_unique<dist::GradientBuckets>(comm, &confidence_.parameters(), bucket_bytes);
  BroadcastState();
}

void Trainer::BroadcastState() {
  if (comm_ == nullptr || !comm_->distributed()) return;
  auto send = [&](nn::ParameterSet<float>& p, nn::Adam<float>& adam) {
    comm_->Broadcast(p.values(), p.size() * sizeof(float), 0, "weight broadcast");
    comm_->Broadcast(adam.first_moment(), adam.size() * sizeof(float), 0, "optimiser broadcast");
    comm_->Broadcast(adam.second_moment(), adam.size() * sizeof(float), 0, "optimiser broadcast");
    std::int64_t step = adam.step();
    comm_->Broadcast(&step, sizeof step, 0, "optimiser broadcast");
    adam.set_step(step);
  };
  send(depth_.parameters(), depth_adam_);
  send(confidence_.parameters(), confidence_adam_);
}

StepReport Trainer::Step(const StereoBatch& batch) {
  StepReport report = Losses(batch, true);
  if (comm_ != nullptr && comm_->distributed()) {
    // One sum of the losses and skip flags: every rank takes the same decision below.
    const auto start = std::chrono::steady_clock::now();
    double values[kReportValues];
    PackReport(report, values);
    comm_->AllreduceSum(values, kReportValues, "loss allreduce");
    if (values[0] > 0.0 && !report.skipped) {
      report.skipped = true;
      report.skip_reason = "another rank's step";
    }
    if (!report.skipped) UnpackReport(values, comm_->size(), &report);
    report.comm_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  if (report.skipped) return report;
  if (!std::isfinite(report.depth.total) || !std::isfinite(report.confidence)) {
    report.skipped = true;
    report.skip_reason = !std::isfinite(report.depth.total) ? "the DepthNet loss" : "the ConfidenceNet loss";
    return report;
  }
  depth_.parameters().ZeroGradients();
  if (depth_buckets_) depth_buckets_->Begin();
  depth_.Backward();
  if (options_.train_confidence) {
    confidence_.parameters().ZeroGradients();
    if (confidence_buckets_) confidence_buckets_->Begin();
    confidence_.Backward();
  }
  // After the sums every rank holds the same mean gradient, so the finiteness test below
  // gives the same answer everywhere.
  if (depth_buckets_) report.comm_seconds += depth_buckets_->Finish();
  if (confidence_buckets_) report.comm_seconds += confidence_buckets_->Finish();
  if (!AllFinite(depth_.parameters().gradients(), depth_.parameter_count()) ||
      (options_.train_confidence &&
       !AllFinite(confidence_.parameters().gradients(), confidence_.parameter_count()))) {
    report.skipped = true;
    report.skip_reason = "a parameter gradient";
    return report;
  }
  report.learning_rate = depth_adam_.Step(&depth_.parameters());
  if (options_.train_confidence) confidence_adam_.Step(&confidence_.parameters());
  return report;
}

StepReport Trainer::Evaluate(const StereoBatch& batch) { return Losses(batch, false); }

void Trainer::Save(const std::string& path, const std::string& metadata) {
  nn::SaveCheckpoint(path,
                     {{"depthnet", depth_.config().Describe(), &depth_.parameters(), &depth_adam_},
                      {"confidencenet", confidence_.config().Describe(), &confidence_.parameters(), &confidence_adam_}},
                     metadata);
}

void Trainer::Load(const std::string& path, std::string* metadata) {
  nn::LoadCheckpoint(path,
                     {{"depthnet", depth_.config().Describe(), &depth_.parameters(), &depth_adam_},
                      {"confidencenet", confidence_.config().Describe(), &confidence_.parameters(), &confidence_adam_}},
                     metadata);
}

}  // namespace zdepth
