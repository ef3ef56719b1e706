#include "src/training/training_run.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/data/batch_loader.h"
#include "src/data/stereo_dataset.h"
#include "src/distributed/communicator.h"
#include "src/io/stereo_pair.h"
#include "src/nn/checkpoint.h"
#include "src/nn/conv_kernel_choice.h"
#include "src/nn/conv_precision.h"
#include "src/trainer/stereo_batch.h"
#include "src/trainer/trainer.h"
#include "src/training/csv_log.h"
#include "src/training/training_pictures.h"
#include "src/training/validation.h"

namespace zdepth {

namespace fs = std::filesystem;

std::string LatestCheckpointPath(const std::string& out) { return out + "/checkpoints/latest.ckpt"; }
std::string BestCheckpointPath(const std::string& out) { return out + "/checkpoints/best.ckpt"; }
std::string KeptCheckpointPath(const std::string& out, std::int64_t step) {
  return out + "/checkpoints/step_" + std::to_string(step) + ".ckpt";
}

namespace {

using Clock = std::chrono::steady_clock;

const std::vector<std::string> kLogColumns = {"step", "epoch", "total", "pm", "vr", "ds", "dc", "ssim", "conf", "lr",
                                              "images_per_s", "load_wait_s", "skipped"};
const std::vector<std::string> kValColumns = {"step", "total", "pm", "vr", "ds", "dc", "ssim", "conf", "abs_rel", "d1_all"};

// The progress line's hint term: L_H and the share of the pixels the hints supervised.
std::string HintText(const StepReport& r) {
  char text[64];
  std::snprintf(text, sizeof(text), " hint %.5f (%.1f %% hinted)", r.hint, 100.0 * r.hinted);
  return text;
}

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) std::snprintf(text, sizeof(text), "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(text, sizeof(text), "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof(text), "%lds", s);
  return text;
}

// The pictures' fixed images: the first sample_images pairs of the validation list, else of
// the training list, at the input size, without augmentation.
struct SampleSet {
  std::vector<StereoSample> samples;
  StereoBatch batch;
};

// Wall times of this process's steps: the sums since the loop began (for the result's means)
// and those of the window since the last progress line (img/s, load_wait_s, comm).
struct StepTimes {
  double step_seconds = 0.0, wait_seconds = 0.0, comm_seconds = 0.0;
  Clock::time_point window_start = Clock::now();
  std::int64_t window_steps = 0;
  double window_wait = 0.0, window_comm = 0.0;

  void Add(double seconds, double wait, double comm) {
    step_seconds += seconds;
    wait_seconds += wait;
    comm_seconds += comm;
    ++window_steps;
    window_wait += wait;
    window_comm += comm;
  }
  double WindowSeconds() const { return std::chrono::duration<double>(Clock::now() - window_start).count(); }
  void StartWindow() {
    window_start = Clock::now();
    window_steps = 0;
    window_wait = 0.0;
    window_comm = 0.0;
  }
};

// One training step: its report and the loader position its batch came from.
struct TrainedStep {
  StepReport report;
  LoaderState from;
};

class Run {
 public:
  Run(const TrainingOptions& o, const volatile std::sig_atomic_t* stop, std::FILE* progress)
      : o_(o), stop_(stop), progress_(progress), comm_(&dist::Communicator::World()), root_(comm_->root()) {}

  // The outline of a run: the private steps below, in the order it takes them.
  TrainingRunResult Execute();

 private:
  void Open();
  void AnnounceRun();
  BatchLoaderOptions LoaderOptions() const;
  TrainedStep TrainStep(BatchPrefetcher* loader, StepTimes* times);
  void ApplySkipPolicy(const StepReport& r);
  bool ProgressDue() const {
    return state_.step % o_.log_every_steps == 0 || state_.step == first_step_ + 1 || state_.step == 1;
  }
  void ReportProgress(const TrainedStep& step, StepTimes* times);
  bool ValidationDue() const { return val_ && state_.step % o_.val_every_steps == 0; }
  bool CheckpointDue() const { return state_.step % o_.save_every_steps == 0 && state_.step < total_steps_; }
  bool KeepDue() const { return o_.keep_every_steps > 0 && state_.step % o_.keep_every_steps == 0; }
  void SaveLatest();  // latest.ckpt and the pictures
  void NoteInterruption(bool stopped, TrainingRunResult* result) const;
  void FillResult(const StepTimes& times, TrainingRunResult* result) const;
  void ReportEnd(const TrainingRunResult& result);

  void Save(const std::string& path);
  void WritePictures();
  void LogStep(const StepReport& r, const LoaderState& from, double images_per_s, double wait);
  // kLogColumns, and with --hints the hint term L_H and the share of pixels it supervised.
  std::vector<std::string> LogColumns() const {
    std::vector<std::string> columns = kLogColumns;
    if (!hints_.empty()) columns.insert(columns.end(), {"hint", "hinted"});
    return columns;
  }
  void ValidateAndKeepBest();
  void Say(const std::string& line) {  // rank 0 alone reports
    if (!root_) return;
    std::fprintf(progress_, "%s\n", line.c_str());
    std::fflush(progress_);
  }
  // Rank 0's checks of the output folder and checkpoint, and their outcome on every rank:
  // an error there is an error of the whole job, never a rank left waiting.
  void OpenCheckpoint();
  bool StopRequested();

  const TrainingOptions& o_;
  const volatile std::sig_atomic_t* stop_;
  std::FILE* progress_;
  dist::Communicator* comm_;
  const bool root_;
  std::optional<StereoDataset> train_, val_;
  std::vector<float> hints_;  // --hints: (pairs, 2, H, W), or empty
  std::optional<std::vector<DenseGroundTruth>> val_gt_;
  std::int64_t batches_per_epoch_ = 0, total_steps_ = 0;
  std::map<std::string, std::string> defining_;
  std::unique_ptr<Trainer> trainer_;
  RunState state_;
  std::int64_t first_step_ = 0;  // state_.step when the loop began (the checkpoint's, resumed)
  StereoBatch train_batch_;      // the step's batch; Set() reuses its storage
  std::unique_ptr<CsvLog> log_, val_log_;
  SampleSet samples_;
};

void Run::OpenCheckpoint() {
  const std::string latest = LatestCheckpointPath(o_.out);
  std::string error, record_text;
  if (root_) {
    try {
      fs::create_directories(o_.out + "/checkpoints");
      if (o_.resume) {
        if (!fs::exists(latest)) throw InputError("--resume: no checkpoint '" + latest + "' to resume from");
        record_text = nn::ReadCheckpointMetadata(latest);
        const RunRecord record = DecodeRunRecord(record_text, latest);
        const auto stored = record.options.find("batch_size");
        if (stored != record.options.end() && stored->second != defining_.at("batch_size"))
          throw InputError("--resume: checkpoint '" + latest + "' was made with a global batch of " + stored->second +
                           " (--batch_size x ranks); this run has " + std::to_string(o_.batch_size) + " x " +
                           std::to_string(o_.ranks) + " = " + defining_.at("batch_size") +
                           ". A run resumes with another rank count only if the global batch stays the same");
        const std::string differs = CompareRunOptions(record.options, defining_, latest);
        if (!differs.empty()) throw InputError("--resume: " + differs);
        try {
          trainer_->Load(latest);
        } catch (const nn::CheckpointError& e) {
          throw InputError(std::string("--resume: ") + e.what());
        }
      } else if (fs::exists(latest)) {
        throw InputError("'" + latest + "' exists: pass --resume to continue that run, or choose another --out");
      }
    } catch (const std::exception& e) {
      error = e.what();
      if (error.empty()) error = "opening the run failed";
    }
  }
  comm_->Broadcast(&error, 0, "start-up broadcast");
  if (!error.empty()) throw InputError(error);
  if (o_.resume) {
    comm_->Broadcast(&record_text, 0, "start-up broadcast");
    const RunRecord record = DecodeRunRecord(record_text, latest);
    state_ = record.state;
    // The kernels the run computed with, before any pass chooses its own (every rank the
    // root's): the resumed steps then round as the interrupted ones would have.
    try {
      nn::KernelChoices::Global().Install(record.kernels);
    } catch (const std::invalid_argument& e) {
      throw InputError("--resume: checkpoint '" + latest + "': " + e.what());
    }
  }
}

void Run::Open() {
  train_ = StereoDataset::Open(o_.data_path, o_.filenames_file);
  batches_per_epoch_ = BatchesPerEpoch(*train_, o_.batch_size * o_.ranks);
  if (!o_.hints.empty()) hints_ = LoadHints(o_.hints, train_->size(), o_.input_width, o_.input_height);
  if (!o_.val_filenames_file.empty()) {
    val_ = StereoDataset::Open(o_.data_path, o_.val_filenames_file);
    val_gt_ = FindDenseGroundTruth(*val_);
  }
  total_steps_ = o_.max_steps >= 0 ? o_.max_steps : o_.num_epochs * batches_per_epoch_;
  defining_ = RunDefiningOptions(o_, train_->size());
  trainer_ = std::make_unique<Trainer>(MakeTrainerOptions(o_, total_steps_));
  OpenCheckpoint();
  // Rank 0's weights and optimiser states (initial or resumed) to every rank.
  if (comm_->distributed()) trainer_->Distribute(comm_, o_.bucket_bytes);
  if (!root_) return;

  log_ = std::make_unique<CsvLog>(o_.out + "/log.csv", LogColumns(), o_.resume, state_.step);
  if (val_) val_log_ = std::make_unique<CsvLog>(o_.out + "/val.csv", kValColumns, o_.resume, state_.step);

  const StereoDataset& source = val_ ? *val_ : *train_;
  for (int i = 0; i < std::min(o_.sample_images, source.size()); ++i)
    samples_.samples.push_back(source.Load(i, o_.input_width, o_.input_height));
}

bool Run::StopRequested() {
  const bool local = stop_ != nullptr && *stop_ != 0;
  return comm_->distributed() ? comm_->Any(local, "stop-flag allreduce") : local;
}

void Run::Save(const std::string& path) {
  if (!root_) return;
  RunRecord record{defining_, state_, nn::KernelChoices::Global().Snapshot()};
  trainer_->Save(path, EncodeRunRecord(record));
}

void Run::WritePictures() {
  if (!root_) return;
  WriteLossCurves(o_.out + "/curves.png", *log_, val_log_.get());
  std::vector<const Image*> lefts, rights;
  for (const StereoSample& s : samples_.samples) {
    lefts.push_back(&s.left);
    rights.push_back(&s.right);
  }
  samples_.batch.Set(lefts, rights);
  const StepReport e = trainer_->Evaluate(samples_.batch);
  if (e.skipped) return;  // diverged weights: nothing worth drawing
  const std::size_t plane = static_cast<std::size_t>(o_.input_width) * o_.input_height;
  std::vector<cv::Mat> rows;
  for (std::size_t b = 0; b < lefts.size(); ++b) {
    const float* disparity = trainer_->depth_net().disparity(0).data() + b * 2 * plane;  // channel 0: left view
    const float* lpm = trainer_->lpm_left().data() + b * plane;
    const float* conf = o_.train_confidence ? trainer_->confidence_net().confidence().data() + b * plane : nullptr;
    const double max_fraction = *std::max_element(disparity, disparity + plane);
    rows.push_back(SampleRow(*lefts[b], disparity, lpm, conf, max_fraction > 0.0 ? max_fraction : 1.0));
  }
  cv::Mat picture;
  cv::vconcat(rows, picture);
  if (!cv::imwrite(o_.out + "/samples.png", picture)) throw std::runtime_error("cannot write " + o_.out + "/samples.png");
}

void Run::LogStep(const StepReport& r, const LoaderState& from, double images_per_s, double wait) {
  if (!root_) return;
  const double epoch = static_cast<double>(from.epoch + 1);
  std::vector<double> row = {static_cast<double>(state_.step), epoch, r.depth.total, r.depth.pm, r.depth.vr, r.depth.ds,
                             r.depth.dc, r.depth.ssim, r.confidence, r.learning_rate, images_per_s, wait,
                             static_cast<double>(state_.skipped_steps)};
  if (!hints_.empty()) row.insert(row.end(), {r.hint, r.hinted});
  log_->Append(row);
}

void Run::ValidateAndKeepBest() {
  if (!root_) return;  // the other ranks wait for rank 0 at the next step's first collective
  const ValidationResult v = Validate(trainer_.get(), *val_, o_.batch_size, o_.input_width, o_.input_height,
                                      val_gt_ ? &*val_gt_ : nullptr);
  val_log_->Append(
      {static_cast<double>(state_.step), v.total, v.pm, v.vr, v.ds, v.dc, v.ssim, v.conf, v.abs_rel, v.d1_all});
  char line[240];
  std::snprintf(line, sizeof(line), "  validation (%d pairs): total %.5f  pm %.5f vr %.5f ds %.5f dc %.5f  conf %.5f",
                v.pairs, v.total, v.pm, v.vr, v.ds, v.dc, v.conf);
  std::string text = line;
  if (std::isfinite(v.abs_rel)) {
    std::snprintf(line, sizeof(line), "  abs_rel %.4f  d1_all %.2f %%", v.abs_rel, v.d1_all);
    text += line;
  }
  Say(text);
  if (std::isfinite(v.total) && v.total < state_.best_val_loss) {
    state_.best_val_loss = v.total;
    state_.best_step = state_.step;
    Save(BestCheckpointPath(o_.out));
  }
}

void Run::AnnounceRun() {
  char line[400];
  std::snprintf(line, sizeof(line),
                "train: %d pairs (%lld batches of %d per epoch), %s net, %dx%d, %lld steps (%s), loss %s, lr %.1e (%s)%s",
                train_->size(), static_cast<long long>(batches_per_epoch_), o_.batch_size,
                NetworkSizeName(o_.net).c_str(), o_.input_width, o_.input_height,
                static_cast<long long>(total_steps_),
                o_.max_steps >= 0 ? "--max_steps" : (std::to_string(o_.num_epochs) + " epochs").c_str(),
                AppearanceChoiceName(o_.loss).c_str(), o_.learning_rate, nn::ScheduleKindName(o_.lr_schedule).c_str(),
                o_.resume ? (", resumed at step " + std::to_string(state_.step)).c_str() : "");
  Say(line);
  if (o_.precision == nn::ConvPrecision::kBf16)
    Say(std::string("precision: bf16 operands in every convolution, sums in float; weights, losses and Adam in "
                    "float (") +
        (nn::Bf16Native() ? "AVX512_BF16" : "portable loop: no AVX512_BF16 here, slower than fp32") + ")");
  if (comm_->distributed()) {
    std::snprintf(line, sizeof(line),
                  "data-parallel: %d ranks x batch %d = global batch %d; gradients averaged in buckets of %.1f MB "
                  "(MPI_Iallreduce during the backward)",
                  comm_->size(), o_.batch_size, o_.batch_size * comm_->size(), o_.bucket_bytes / 1048576.0);
    Say(line);
  }
}

BatchLoaderOptions Run::LoaderOptions() const {
  BatchLoaderOptions loader_options{o_.batch_size, o_.input_width, o_.input_height, o_.seed, true, o_.augment, {}};
  if (!hints_.empty()) loader_options.hints = &hints_;
  loader_options.ranks = comm_->size();
  loader_options.rank = comm_->rank();
  return loader_options;
}

// Loads the next batch, trains on it and advances the run state past it.
TrainedStep Run::TrainStep(BatchPrefetcher* loader, StepTimes* times) {
  const auto start = Clock::now();
  const double waited_before = loader->wait_seconds();
  LoadedBatch loaded = loader->Next();
  const double wait = loader->wait_seconds() - waited_before;
  std::vector<const Image*> lefts, rights;
  for (std::size_t b = 0; b < loaded.left.size(); ++b) {
    lefts.push_back(&loaded.left[b]);
    rights.push_back(&loaded.right[b]);
  }
  train_batch_.Set(lefts, rights);
  if (!loaded.left_hint.empty()) train_batch_.SetHints(loaded.left_hint, loaded.right_hint);
  TrainedStep step{trainer_->Step(train_batch_), loaded.state};
  ++state_.step;
  state_.loader = NextLoaderState(loaded.state, batches_per_epoch_);
  times->Add(std::chrono::duration<double>(Clock::now() - start).count(), wait, step.report.comm_seconds);
  return step;
}

// A step with a non-finite output, loss or gradient (which made no update) is counted and
// reported; --max_nonfinite_steps of them in a row end the run, the last checkpoint kept as it was.
void Run::ApplySkipPolicy(const StepReport& r) {
  if (!r.skipped) {
    state_.consecutive_skipped = 0;
    return;
  }
  ++state_.skipped_steps;
  ++state_.consecutive_skipped;
  Say("  step " + std::to_string(state_.step) + " skipped: " + r.skip_reason + " is not finite (" +
      std::to_string(state_.skipped_steps) + " skipped so far, " + std::to_string(state_.consecutive_skipped) +
      " in a row)");
  if (state_.consecutive_skipped >= o_.max_nonfinite_steps)
    throw std::runtime_error(std::to_string(state_.consecutive_skipped) +
                             " non-finite steps in a row (--max_nonfinite_steps " +
                             std::to_string(o_.max_nonfinite_steps) + "), the last at step " +
                             std::to_string(state_.step) + " (" + r.skip_reason +
                             "); the run stops, the last checkpoint '" + LatestCheckpointPath(o_.out) +
                             "' is kept as it was");
}

// A log.csv row and a progress line over the window since the previous one; starts the next window.
void Run::ReportProgress(const TrainedStep& step, StepTimes* times) {
  const StepReport& r = step.report;
  const double window = times->WindowSeconds();
  const double images_per_s = times->window_steps * o_.batch_size * comm_->size() / std::max(window, 1e-9);
  const double mean_step = times->step_seconds / static_cast<double>(state_.step - first_step_);
  LogStep(r, step.from, images_per_s, times->window_wait / times->window_steps);
  char line[400];
  std::snprintf(line, sizeof(line),
                "epoch %lld/%lld  step %lld/%lld  total %.5f  pm %.5f vr %.5f ds %.5f dc %.5f%s%s  conf %.5f  lr %.1e  "
                "%.2f img/s%s  ETA %s",
                static_cast<long long>(step.from.epoch + 1),
                static_cast<long long>((total_steps_ + batches_per_epoch_ - 1) / batches_per_epoch_),
                static_cast<long long>(state_.step), static_cast<long long>(total_steps_), r.depth.total,
                r.depth.pm, r.depth.vr, r.depth.ds, r.depth.dc,
                o_.loss == AppearanceChoice::kSsimL1 ? (" ssim " + std::to_string(r.depth.ssim)).c_str() : "",
                hints_.empty() ? "" : HintText(r).c_str(), r.confidence, r.learning_rate, images_per_s,
                comm_->distributed()
                    ? ("  comm " + std::to_string(times->window_comm / times->window_steps).substr(0, 5) + " s/step")
                          .c_str()
                    : "",
                Duration(mean_step * static_cast<double>(total_steps_ - state_.step)).c_str());
  Say(line);
  times->StartWindow();
}

void Run::SaveLatest() {
  Save(LatestCheckpointPath(o_.out));
  WritePictures();
}

// Stopped by a signal: this process's, or another rank's (seen in the stop flags' allreduce).
void Run::NoteInterruption(bool stopped, TrainingRunResult* result) const {
  if (stopped || (stop_ != nullptr && *stop_ != 0)) {
    result->interrupted = true;
    result->signal = stop_ != nullptr && *stop_ != 0 ? *stop_ : SIGTERM;  // another rank's signal
  }
}

// The final state and this process's mean times per step.
void Run::FillResult(const StepTimes& times, TrainingRunResult* result) const {
  const std::int64_t done = state_.step - first_step_;
  result->state = state_;
  result->step_seconds = done > 0 ? times.step_seconds / done : 0.0;
  result->load_wait_seconds = done > 0 ? times.wait_seconds / done : 0.0;
  result->comm_seconds = done > 0 ? times.comm_seconds / done : 0.0;
}

void Run::ReportEnd(const TrainingRunResult& result) {
  const std::int64_t done = state_.step - first_step_;
  char line[400];
  std::snprintf(line, sizeof(line), "%s at step %lld/%lld; %lld skipped; wrote %s%s",
                result.interrupted ? (std::string("stopped by signal ") + std::to_string(result.signal)).c_str()
                                   : "done",
                static_cast<long long>(state_.step), static_cast<long long>(total_steps_),
                static_cast<long long>(state_.skipped_steps), LatestCheckpointPath(o_.out).c_str(),
                state_.best_step >= 0 ? (" and " + BestCheckpointPath(o_.out) + " (step " +
                                         std::to_string(state_.best_step) + ")").c_str()
                                      : "");
  Say(line);
  if (done > 0) {
    std::snprintf(line, sizeof(line), "mean step %.3f s, of which %.3f s waiting for data%s", result.step_seconds,
                  result.load_wait_seconds,
                  comm_->distributed()
                      ? (" and " + std::to_string(result.comm_seconds).substr(0, 5) + " s waiting for communication (" +
                         std::to_string(comm_->size()) + " ranks)").c_str()
                      : "");
    Say(line);
  }
  const nn::KernelChoices& kernels = nn::KernelChoices::Global();
  if (kernels.measured_keys() > 0) {
    // Paid in the first steps (their times include it), once per machine: the choices are
    // cached (src/nn/conv_kernel_choice.h).
    std::snprintf(line, sizeof(line), "convolution kernels: %d passes measured in %.1f s", kernels.measured_keys(),
                  kernels.tuning_seconds());
    Say(line);
  }
}

TrainingRunResult Run::Execute() {
  comm_->set_timeout_seconds(o_.mpi_timeout_seconds);
  // Before any network is shaped (the fused upconvs are decided then; conv_precision.h).
  const nn::ScopedConvPrecision precision(o_.precision);
  Open();
  omp_set_num_threads(o_.threads);
  AnnounceRun();
  BatchPrefetcher loader(&*train_, LoaderOptions(), state_.loader, o_.prefetch_batches);
  first_step_ = state_.step;
  StepTimes times;
  bool stopped = false;
  while (state_.step < total_steps_ && !(stopped = StopRequested())) {
    const TrainedStep step = TrainStep(&loader, &times);
    ApplySkipPolicy(step.report);
    if (ProgressDue()) ReportProgress(step, &times);
    if (ValidationDue()) ValidateAndKeepBest();
    if (CheckpointDue()) SaveLatest();
    if (KeepDue() && state_.step < total_steps_) Save(KeptCheckpointPath(o_.out, state_.step));
  }
  TrainingRunResult result;
  NoteInterruption(stopped, &result);
  if (val_ && !result.interrupted && state_.best_step < 0) ValidateAndKeepBest();  // a run shorter than one interval
  SaveLatest();
  if (KeepDue()) Save(KeptCheckpointPath(o_.out, state_.step));  // the state latest.ckpt holds
  FillResult(times, &result);
  ReportEnd(result);
  return result;
}

}  // namespace

TrainingRunResult RunTraining(const TrainingOptions& options, const volatile std::sig_atomic_t* stop_signal,
                              std::FILE* progress) {
  const std::string bad = ValidateTrainingOptions(options);
  if (!bad.empty()) throw InputError(bad);
  Run run(options, stop_signal, progress);
  return run.Execute();
}

}  // namespace zdepth
