// Data-parallel training under mpirun (issue 14), end to end with build/experiments/train on
// a tiny synthetic world (3 drives x 4 frames at 320x160: 6 training pairs) and the tiny net:
// - 2 ranks x batch 2 and 1 process x batch 4 see the same pairs and augmentation draws
//   (global epoch positions) and average the same gradients: after 10 steps at the paper's
//   learning rate their weights agree to 1e-5 relative (float sums in another order), and so
//   do predict's disparities (at 1e-3 Adam amplifies the rounding differences past 1e-4
//   within 10 steps, while the per-step losses still agree to 8 digits);
// - a rank killed with SIGKILL ends the job with a non-zero exit, not a hang; --resume
//   under 2 ranks then ends bit-identical to an uninterrupted 2-rank run;
// - a 2 x 2 run interrupted at step >= 4 resumes as 1 x 4 (the same global batch), trains
//   the remaining steps and ends where an uninterrupted 2 x 2 run ends; 1 x 2 is a clear error;
// - rank 0 alone writes the run's files.
// Built only with ZDEPTH_MPI. mpirun runs as root in CI: the OMPI_ALLOW_RUN_AS_ROOT variables,
// oversubscription allowed, one OpenMP thread per rank.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "src/kitti/npy.h"
#include "tests/child_process.h"
#include "tests/synthetic_world_fixture.h"
#include "src/nn/checkpoint.h"
#include "src/trainer/trainer.h"
#include "src/training/run_state.h"
#include "src/training/training_options.h"
#include "src/world/synthetic_kitti_world.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

const std::string kTrain = std::string(ZDEPTH_BINARY_DIR) + "/experiments/train";
const std::string kPredict = std::string(ZDEPTH_BINARY_DIR) + "/experiments/predict";
const std::string kMpirun = ZDEPTH_MPIEXEC;
constexpr int kSteps = 10;

using testing::CheckpointStep;
using testing::Outcome;
using testing::ReadFile;
using testing::RunProgram;
using testing::Spawn;
using testing::WaitFor;

// mpirun's arguments for n ranks of one OpenMP thread each.
std::vector<std::string> MpiArgs(int ranks, const std::vector<std::string>& program_and_args) {
  std::vector<std::string> a = {"-np", std::to_string(ranks), "--oversubscribe", "-x", "OMP_NUM_THREADS=1"};
  a.insert(a.end(), program_and_args.begin(), program_and_args.end());
  return a;
}

constexpr double kJobTimeout = 300;  // s: a test's job that takes longer has hung

// The processes whose command line holds `needle` and whose environment has
// OMPI_COMM_WORLD_RANK=<rank>.
std::vector<pid_t> RankProcesses(const std::string& needle, int rank) {
  std::vector<pid_t> pids;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmdline = ReadFile(entry.path().string() + "/cmdline");
    if (cmdline.find(needle) == std::string::npos || cmdline.find("mpirun") == 0) continue;
    const std::string env = ReadFile(entry.path().string() + "/environ");
    if (env.find("OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + std::string(1, '\0')) != std::string::npos)
      pids.push_back(std::stoi(name));
  }
  return pids;
}

class DistributedTraining : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    setenv("OMP_NUM_THREADS", "1", 1);
    // Containers often forbid the cross-memory attach of OpenMPI's shared-memory transport.
    setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 1);
    root_ = (fs::temp_directory_path() / ("zdepth_mpi_" + std::to_string(getpid()))).string();
    const world::WorldOptions w = testing::TinyTrainingWorld(root_ + "/world");
    world::GenerateWorld(w, [](int, int) {});
    data_ = w.out;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static std::vector<std::string> TrainArgs(const std::string& out, int batch, std::vector<std::string> extra = {}) {
    std::vector<std::string> a = {kTrain, "--data_path", data_, "--filenames_file", data_ + "/splits/train_files.txt",
                                  "--net", "tiny", "--input_width", "256", "--input_height", "128", "--batch_size",
                                  std::to_string(batch), "--max_steps", std::to_string(kSteps), "--learning_rate",
                                  "1e-4", "--log_every_steps", "1", "--save_every_steps", "4", "--threads", "1",
                                  "--seed", "3", "--mpi_timeout_s", "60", "--out", out};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static Outcome Single(const std::string& out, int batch, std::vector<std::string> extra = {}) {
    std::vector<std::string> a = TrainArgs(out, batch, extra);
    return RunProgram(a[0], std::vector<std::string>(a.begin() + 1, a.end()), out + ".log", kJobTimeout);
  }
  static Outcome Ranks(int n, const std::string& out, int batch, std::vector<std::string> extra = {}) {
    return RunProgram(kMpirun, MpiArgs(n, TrainArgs(out, batch, extra)), out + ".log", kJobTimeout);
  }
  // Both networks' weights of a run's latest checkpoint, in one vector.
  static std::vector<float> Weights(const std::string& out) {
    TrainingOptions t;
    t.net = NetworkSize::kTiny;
    Trainer trainer(MakeTrainerOptions(t, kSteps));
    trainer.Load(out + "/checkpoints/latest.ckpt");
    std::vector<float> w;
    for (const nn::ParameterSet<float>* p :
         {&trainer.depth_net().parameters(), &trainer.confidence_net().parameters()})
      w.insert(w.end(), p->values(), p->values() + p->size());
    return w;
  }
  static double RelativeDifference(const std::vector<float>& a, const std::vector<float>& b) {
    double diff = 0, norm = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      diff += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
      norm += double(a[i]) * a[i];
    }
    return std::sqrt(diff / norm);
  }
  static inline std::string root_, data_;
};

TEST_F(DistributedTraining, TwoRanksOfBatchTwoEqualOneProcessOfBatchFour) {
  const Outcome one = Single(root_ + "/one_x4", 4);
  ASSERT_EQ(one.code, 0) << one.output;
  const Outcome two = Ranks(2, root_ + "/two_x2", 2);
  ASSERT_EQ(two.code, 0) << two.output;
  EXPECT_NE(two.output.find("2 ranks x batch 2 = global batch 4"), std::string::npos) << two.output;
  EXPECT_NE(two.output.find("comm "), std::string::npos) << "the progress line shows the communication time";
  const std::vector<float> a = Weights(root_ + "/one_x4"), b = Weights(root_ + "/two_x2");
  ASSERT_EQ(a.size(), b.size());
  const std::vector<float> initial = [&] {
    TrainingOptions t;
    t.net = NetworkSize::kTiny;
    t.seed = 3;
    Trainer trainer(MakeTrainerOptions(t, kSteps));
    std::vector<float> w;
    for (const nn::ParameterSet<float>* p :
         {&trainer.depth_net().parameters(), &trainer.confidence_net().parameters()})
      w.insert(w.end(), p->values(), p->values() + p->size());
    return w;
  }();
  // The runs moved the weights (so agreeing means something) and agree far more closely than that.
  EXPECT_GT(RelativeDifference(a, initial), 1e-3);
  std::printf("relative weight difference, 2 x 2 against 1 x 4: %.3g\n", RelativeDifference(a, b));
  EXPECT_LT(RelativeDifference(a, b), 1e-5);
  // The comparison tells data apart: a run whose steps see other pairs (1 x batch 2) is far off.
  const Outcome other = Single(root_ + "/one_x2", 2);
  ASSERT_EQ(other.code, 0) << other.output;
  EXPECT_GT(RelativeDifference(a, Weights(root_ + "/one_x2")), 10 * 1e-5);
  // Rank 0 alone wrote the run's files; its log has one row per step.
  EXPECT_TRUE(fs::exists(root_ + "/two_x2/log.csv"));
  // Predictions of the two checkpoints agree.
  for (const std::string run : {"one_x4", "two_x2"}) {
    const Outcome p = RunProgram(kPredict,
                          {"--checkpoint", root_ + "/" + run + "/checkpoints/latest.ckpt", "--data_path", data_,
                           "--filenames_file", data_ + "/splits/val_files.txt", "--out", root_ + "/" + run + "_pred",
                           "--threads", "1"},
                          root_ + "/" + run + "_pred.log", kJobTimeout);
    ASSERT_EQ(p.code, 0) << p.output;
  }
  const auto da = kitti::ReadNpyFloatStack(root_ + "/one_x4_pred/disparities.npy");
  const auto db = kitti::ReadNpyFloatStack(root_ + "/two_x2_pred/disparities.npy");
  ASSERT_EQ(da.data.size(), db.data.size());
  double worst = 0, mean = 0;
  for (std::size_t i = 0; i < da.data.size(); ++i) {
    worst = std::max(worst, std::abs(double(da.data[i]) - db.data[i]));
    mean += da.data[i] / da.data.size();
  }
  EXPECT_LT(worst, 1e-4 * mean + 1e-7) << "mean disparity " << mean;
}

TEST_F(DistributedTraining, AKilledRankEndsTheJobAndTwoRanksResumeBitIdentically) {
  const Outcome reference = Ranks(2, root_ + "/reference", 2);
  ASSERT_EQ(reference.code, 0) << reference.output;

  const std::string out = root_ + "/killed";
  const std::vector<std::string> args = MpiArgs(2, TrainArgs(out, 2));
  const pid_t job = Spawn(kMpirun, args, out + ".log");
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (CheckpointStep(out + "/checkpoints/latest.ckpt") < 4 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GE(CheckpointStep(out + "/checkpoints/latest.ckpt"), 4) << ReadFile(out + ".log");
  const std::vector<pid_t> victims = RankProcesses(out, 1);
  ASSERT_EQ(victims.size(), 1u) << "rank 1 of the job not found";
  const auto killed_at = std::chrono::steady_clock::now();
  kill(victims[0], SIGKILL);
  const int code = WaitFor(job, 120);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  const std::string log = ReadFile(out + ".log");
  std::printf("rank 1 killed at step >= 4: the job exited with %d after %.1f s\n", code, seconds);
  EXPECT_NE(code, 0) << log;
  EXPECT_NE(code, -1) << "the job hung after a rank died: " << log;
  EXPECT_LT(seconds, 90.0);
  EXPECT_NE(log.find("signal 9"), std::string::npos) << "mpirun names the killed rank: " << log;
  ASSERT_LT(CheckpointStep(out + "/checkpoints/latest.ckpt"), kSteps);

  const Outcome resumed = Ranks(2, out, 2, {"--resume"});
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed at step"), std::string::npos) << resumed.output;
  EXPECT_TRUE(Weights(out) == Weights(root_ + "/reference")) << "relative difference "
                                                              << RelativeDifference(Weights(out), Weights(root_ + "/reference"));
}

// Interrupts an n-rank job of batch b once its checkpoint is at step >= 4 (and < kSteps),
// killing the whole job; returns the checkpoint's step.
std::int64_t TrainUntilInterrupted(const std::vector<std::string>& mpirun_args, const std::string& out) {
  const pid_t job = Spawn(kMpirun, mpirun_args, out + ".log");
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (CheckpointStep(out + "/checkpoints/latest.ckpt") < 4 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(-job, SIGKILL);
  WaitFor(job, 60);
  // Ranks that left mpirun's process group must not write on into the resumed run.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (;;) {
    std::vector<pid_t> left = RankProcesses(out, 0);
    for (pid_t p : RankProcesses(out, 1)) left.push_back(p);
    if (left.empty() || std::chrono::steady_clock::now() > deadline) break;
    for (pid_t p : left) kill(p, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return CheckpointStep(out + "/checkpoints/latest.ckpt");
}

TEST_F(DistributedTraining, ResumingNeedsTheSameGlobalBatchAndARegroupedRunTrainsOn) {
  const Outcome reference = Ranks(2, root_ + "/regroup_reference", 2);
  ASSERT_EQ(reference.code, 0) << reference.output;
  const std::string out = root_ + "/regroup";
  const std::int64_t at = TrainUntilInterrupted(MpiArgs(2, TrainArgs(out, 2)), out);
  ASSERT_GE(at, 4) << ReadFile(out + ".log");
  ASSERT_LT(at, kSteps) << "the job finished before it could be interrupted";
  const std::vector<float> interrupted = Weights(out);
  // Different global batch: 1 x 2 against the checkpoint's 2 x 2.
  const Outcome wrong = Single(out, 2, {"--resume"});
  EXPECT_NE(wrong.code, 0);
  EXPECT_NE(wrong.output.find("global batch of 4"), std::string::npos) << wrong.output;
  EXPECT_NE(wrong.output.find("1 = 2"), std::string::npos) << wrong.output;
  // The same global batch with one process: accepted, it trains the remaining steps, and
  // ends where the uninterrupted 2 x 2 run ended (to the 1e-5 of 2 x 2 against 1 x 4).
  const Outcome regrouped = Single(out, 4, {"--resume"});
  ASSERT_EQ(regrouped.code, 0) << regrouped.output;
  EXPECT_NE(regrouped.output.find("resumed at step " + std::to_string(at)), std::string::npos) << regrouped.output;
  EXPECT_EQ(CheckpointStep(out + "/checkpoints/latest.ckpt"), kSteps);
  const std::vector<float> final_weights = Weights(out), reference_weights = Weights(root_ + "/regroup_reference");
  EXPECT_GT(RelativeDifference(final_weights, interrupted), 1e-4) << "the regrouped run did not train";
  std::printf("relative weight difference, 2 x 2 to step %lld then 1 x 4, against 2 x 2 throughout: %.3g\n",
              static_cast<long long>(at), RelativeDifference(final_weights, reference_weights));
  EXPECT_LT(RelativeDifference(final_weights, reference_weights), 1e-5);
}

// Rank 0 alone writes the run's files: a 2-rank run's log.csv has each step once, in order
// (two writers would duplicate, interleave or truncate rows), and its folder holds only
// the files of a single-process run.
TEST_F(DistributedTraining, RankZeroAloneWritesTheRunsFiles) {
  const Outcome two = Ranks(2, root_ + "/writers_two", 2);
  ASSERT_EQ(two.code, 0) << two.output;
  const Outcome one = Single(root_ + "/writers_one", 4);
  ASSERT_EQ(one.code, 0) << one.output;
  std::ifstream log(root_ + "/writers_two/log.csv");
  std::string line;
  ASSERT_TRUE(std::getline(log, line));
  EXPECT_EQ(line.rfind("step,", 0), 0u) << line;
  std::vector<long> steps;
  while (std::getline(log, line)) steps.push_back(std::stol(line.substr(0, line.find(','))));
  std::vector<long> expected(kSteps);
  for (int i = 0; i < kSteps; ++i) expected[i] = i + 1;  // --log_every_steps 1
  EXPECT_EQ(steps, expected);
  auto listing = [](const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
    std::sort(names.begin(), names.end());
    return names;
  };
  EXPECT_EQ(listing(root_ + "/writers_two"), listing(root_ + "/writers_one"));
}

}  // namespace
}  // namespace zdepth
