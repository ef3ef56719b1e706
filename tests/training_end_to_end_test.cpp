// build/experiments/train and build/experiments/predict end to end, on a tiny synthetic
// world in KITTI's layout (src/world/, issue 10: 3 drives x 4 frames at 320x160, 6 training and
// 2 validation pairs with dense GT) with the tiny net:
// - the training loss falls;
// - a run killed with SIGKILL and resumed with --resume ends with a checkpoint that is
//   byte-identical to an uninterrupted run's (weights, Adam moments, run state), and so does
//   a run stopped with SIGTERM (which saves before it exits);
// - a run resumed under the measured kernel choice computes with the kernels its checkpoint
//   records, whatever the kernel cache says by then;
// - --max_steps 0 saves the initial weights; non-finite steps stop the run with an error;
// - predict writes valid .npy files: the shapes, DepthNet's range, monodepth's post-processing
//   recomputed from a separate prediction on the mirrored images, depth = f B / (d W);
// - bad input gives a clear error and a non-zero exit.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "src/data/augmentation.h"
#include "src/image/cv_convert.h"
#include "src/inference/disparity_post_process.h"
#include "src/kitti/npy.h"
#include "tests/child_process.h"
#include "tests/synthetic_world_fixture.h"
#include "src/nn/checkpoint.h"
#include "src/trainer/trainer.h"
#include "src/training/run_state.h"
#include "src/training/training_options.h"
#include <opencv2/imgcodecs.hpp>

#include "src/image/pyramid.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/file_list.h"
#include "src/world/synthetic_kitti_world.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

const std::string kTrain = std::string(ZDEPTH_BINARY_DIR) + "/experiments/train";
const std::string kPredict = std::string(ZDEPTH_BINARY_DIR) + "/experiments/predict";
constexpr int kSteps = 12, kSaveEvery = 4;

using testing::CheckpointStep;
using testing::Outcome;
using testing::ReadFile;
using testing::RunProgram;
using testing::Spawn;
using testing::WaitFor;

// The total of val.csv's last row (the column after the step).
double LastValidationTotal(const std::string& csv) {
  const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  return std::stod(last.substr(last.find(',') + 1));
}

// The log without its timing columns (images_per_s, load_wait_s).
std::string LossColumns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string c;
    while (std::getline(s, c, ',')) cells.push_back(c);
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i != 10 && i != 11) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

class TrainingEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = (fs::temp_directory_path() / ("zdepth_e2e_" + std::to_string(getpid()))).string();
    const world::WorldOptions w = testing::TinyTrainingWorld(root_ + "/world");
    world::GenerateWorld(w, [](int, int) {});
    world_.root = w.out;
    world_.train_list = w.out + "/splits/train_files.txt";
    world_.val_list = w.out + "/splits/val_files.txt";
    world_.entries = kitti::ReadStereoList(world_.val_list);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static std::vector<std::string> Args(const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> a = {"--data_path", world_.root, "--filenames_file", world_.train_list,
                                  "--val_filenames_file", world_.val_list, "--net", "tiny", "--input_width", "256",
                                  "--input_height", "128", "--batch_size", "2", "--max_steps", std::to_string(kSteps),
                                  "--learning_rate", "1e-2", "--log_every_steps", "1", "--save_every_steps",
                                  std::to_string(kSaveEvery), "--val_every_steps", "6", "--threads", "1",
                                  "--seed", "5", "--out", out};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  // The uninterrupted reference run in root_/reference, made once per process (CTest runs
  // every test in a process of its own).
  static const Outcome& Reference() {
    static const Outcome reference = RunProgram(kTrain, Args(root_ + "/reference"), root_ + "/reference.log");
    return reference;
  }
  // The same run with --max_steps 0: the untrained networks, validated once.
  static const Outcome& Untrained() {
    static const Outcome untrained =
        RunProgram(kTrain, Args(root_ + "/untrained", {"--max_steps", "0"}), root_ + "/untrained.log");
    return untrained;
  }
  static std::string Latest(const std::string& out) { return out + "/checkpoints/latest.ckpt"; }

  // Starts a run, waits until its first checkpoint exists, sends the signal.
  static std::int64_t InterruptAfterFirstCheckpoint(const std::string& out, int signal) {
    const pid_t pid = Spawn(kTrain, Args(out), out + ".log");
    std::int64_t step = -1;
    const auto start = std::chrono::steady_clock::now();
    while ((step = CheckpointStep(Latest(out))) < kSaveEvery &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(600))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    kill(pid, signal);
    WaitFor(pid);
    return step;
  }

  static std::string root_;
  struct World {
    std::string root, train_list, val_list;
    std::vector<kitti::StereoListEntry> entries;  // the validation pairs
  };
  static World world_;
};
std::string TrainingEndToEnd::root_;
TrainingEndToEnd::World TrainingEndToEnd::world_;

TEST_F(TrainingEndToEnd, TheLossFallsAndEveryOutputIsWritten) {
  const Outcome& reference = Reference();
  ASSERT_EQ(reference.code, 0) << reference.output;
  const std::string out = root_ + "/reference";
  for (const char* f : {"/log.csv", "/val.csv", "/curves.png", "/samples.png", "/checkpoints/latest.ckpt",
                        "/checkpoints/best.ckpt"})
    EXPECT_TRUE(fs::exists(out + f)) << f;
  // log.csv: every step logged (--log_every_steps 1).
  std::istringstream log(ReadFile(out + "/log.csv"));
  std::string line;
  std::getline(log, line);
  EXPECT_EQ(line, "step,epoch,total,pm,vr,ds,dc,ssim,conf,lr,images_per_s,load_wait_s,skipped");
  int rows = 0;
  while (std::getline(log, line)) ++rows;
  EXPECT_EQ(rows, kSteps);
  // The validation loss (fixed frames, no augmentation) after 12 steps against the untrained
  // networks' (--max_steps 0, same seed). The numbers are fixed by the seed: 0.3664 -> 0.2583.
  const Outcome& untrained = Untrained();
  ASSERT_EQ(untrained.code, 0) << untrained.output;
  const double before = LastValidationTotal(ReadFile(root_ + "/untrained/val.csv"));
  const double after = LastValidationTotal(ReadFile(out + "/val.csv"));
  std::printf("validation L_total: untrained %.4f, after %d steps %.4f\n", before, kSteps, after);
  EXPECT_LT(after, 0.85 * before);
  // The world has dense GT next to the validation images: abs_rel and D1-all are filled in.
  const std::string val = ReadFile(out + "/val.csv");
  EXPECT_EQ(val.substr(0, val.find('\n')), "step,total,pm,vr,ds,dc,ssim,conf,abs_rel,d1_all");
  EXPECT_EQ(val.find(",\n"), std::string::npos) << val;  // no empty cell
  EXPECT_EQ(CheckpointStep(Latest(out)), kSteps);
  EXPECT_NE(reference.output.find("ETA"), std::string::npos);
  // samples.png: 2 validation images (rows), 4 panels of 256x128 each.
  const cv::Mat samples = cv::imread(out + "/samples.png");
  EXPECT_EQ(samples.cols, 4 * 256);
  EXPECT_EQ(samples.rows, 2 * 128);
}

TEST_F(TrainingEndToEnd, AKilledRunResumesBitIdentically) {
  const Outcome& reference = Reference();
  ASSERT_EQ(reference.code, 0) << reference.output;
  const std::string out = root_ + "/killed";
  const std::int64_t killed_at = InterruptAfterFirstCheckpoint(out, SIGKILL);
  std::printf("killed with SIGKILL after the checkpoint of step %lld\n", static_cast<long long>(killed_at));
  ASSERT_GE(killed_at, kSaveEvery);
  ASSERT_LT(CheckpointStep(Latest(out)), kSteps) << "the run ended before the kill; nothing was resumed";
  const Outcome resumed = RunProgram(kTrain, Args(out, {"--resume"}), out + ".resume.log");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed at step"), std::string::npos) << resumed.output;
  EXPECT_TRUE(ReadFile(Latest(out)) == ReadFile(Latest(root_ + "/reference")))
      << "the resumed run's latest.ckpt differs from the uninterrupted run's";
  EXPECT_TRUE(ReadFile(out + "/checkpoints/best.ckpt") == ReadFile(root_ + "/reference/checkpoints/best.ckpt"));
  EXPECT_EQ(LossColumns(ReadFile(out + "/log.csv")), LossColumns(ReadFile(root_ + "/reference/log.csv")));
  EXPECT_EQ(ReadFile(out + "/val.csv"), ReadFile(root_ + "/reference/val.csv"));
}

// --keep_every_steps 4 keeps checkpoints/step_{4,8,12}.ckpt and nothing else, changes nothing
// that is trained (its last kept checkpoint and latest.ckpt equal the reference run's), and a
// kept checkpoint holds the whole run state of its step: resumed from step_4.ckpt, the run ends
// with the reference's latest.ckpt.
TEST_F(TrainingEndToEnd, KeptCheckpointsHoldTheirStepAndChangeNothing) {
  const Outcome& reference = Reference();
  ASSERT_EQ(reference.code, 0) << reference.output;
  const std::string out = root_ + "/kept";
  const Outcome kept = RunProgram(kTrain, Args(out, {"--keep_every_steps", "4"}), out + ".log");
  ASSERT_EQ(kept.code, 0) << kept.output;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(out + "/checkpoints"))
    files += entry.path().filename().string().rfind("step_", 0) == 0;
  EXPECT_EQ(files, 3);
  for (int step : {4, 8, 12}) EXPECT_EQ(CheckpointStep(out + "/checkpoints/step_" + std::to_string(step) + ".ckpt"), step);
  const std::string end = ReadFile(Latest(root_ + "/reference"));
  EXPECT_TRUE(ReadFile(Latest(out)) == end);
  EXPECT_TRUE(ReadFile(out + "/checkpoints/step_12.ckpt") == end);

  const std::string from = root_ + "/from_step_4";
  fs::create_directories(from + "/checkpoints");
  fs::copy_file(out + "/checkpoints/step_4.ckpt", Latest(from));
  const Outcome resumed = RunProgram(kTrain, Args(from, {"--resume"}), from + ".log");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed at step 4"), std::string::npos) << resumed.output;
  EXPECT_TRUE(ReadFile(Latest(from)) == end) << "the run resumed from step_4.ckpt ends elsewhere";
  EXPECT_NE(RunProgram(kTrain, Args(root_ + "/bad_keep", {"--keep_every_steps", "-1"}), root_ + "/bad_keep.log").code, 0);
}

TEST_F(TrainingEndToEnd, SigtermSavesAndTheRunResumesBitIdentically) {
  const Outcome& reference = Reference();
  ASSERT_EQ(reference.code, 0) << reference.output;
  const std::string out = root_ + "/terminated";
  InterruptAfterFirstCheckpoint(out, SIGTERM);
  const std::string log = ReadFile(out + ".log");
  const std::int64_t saved = CheckpointStep(Latest(out));
  ASSERT_NE(log.find("stopped by signal 15 at step " + std::to_string(saved)), std::string::npos) << log;
  ASSERT_LT(saved, kSteps);
  const Outcome resumed = RunProgram(kTrain, Args(out, {"--resume"}), out + ".resume.log");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_TRUE(ReadFile(Latest(out)) == ReadFile(Latest(root_ + "/reference")));
}

// The measured kernel choice (src/nn/conv_kernel_choice.h): a run resumes with the kernels
// its checkpoint records, whatever the cache says by then. The reference and the first leg
// share a cache; the resumed leg's cache names another kernel (gemm, or no fusion) for every
// pass the checkpoint records, so only the record can make it bit-identical.
TEST_F(TrainingEndToEnd, AResumedRunComputesWithTheKernelsItsCheckpointRecords) {
#if !(defined(__AVX2__) && defined(__FMA__))
  GTEST_SKIP() << "one kernel per pass in this build (im2col + GEMM): nothing is measured";
#endif
  struct Environment {  // the suite's rules policy and no cache again at the end
    ~Environment() {
      setenv("ZDEPTH_CONV_KERNELS", "rules", 1);
      setenv("ZDEPTH_KERNEL_CACHE", "none", 1);
    }
  } restore;
  const std::string cache = root_ + "/measured_cache.tsv", other_cache = root_ + "/other_cache.tsv";
  setenv("ZDEPTH_CONV_KERNELS", "measured", 1);
  setenv("ZDEPTH_KERNEL_CACHE", cache.c_str(), 1);
  const std::string reference = root_ + "/measured_reference", out = root_ + "/measured_killed";
  const Outcome uninterrupted = RunProgram(kTrain, Args(reference), reference + ".log");
  ASSERT_EQ(uninterrupted.code, 0) << uninterrupted.output;
  EXPECT_NE(uninterrupted.output.find("convolution kernels: "), std::string::npos) << uninterrupted.output;
  InterruptAfterFirstCheckpoint(out, SIGKILL);
  ASSERT_LT(CheckpointStep(Latest(out)), kSteps) << "the run ended before the kill; nothing was resumed";
  const RunRecord record = DecodeRunRecord(nn::ReadCheckpointMetadata(Latest(out)), Latest(out));
  ASSERT_FALSE(record.kernels.empty()) << "the checkpoint records no kernel";

  // The other cache: every line of the first, the recorded passes switched to another kernel.
  std::istringstream lines(ReadFile(cache));
  std::string line, rewritten;
  int switched = 0;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, '\t');) f.push_back(cell);
    ASSERT_EQ(f.size(), 5u) << line;
    const auto recorded = record.kernels.find(f[1] + " " + f[2]);
    if (recorded != record.kernels.end()) {
      const std::string other = f[1] == "upsampled" ? (f[3] == "fused" ? "unfused" : "fused") : "gemm";
      if (f[3] != other && recorded->second == f[3]) {
        f[3] = other;
        ++switched;
      }
    }
    rewritten += f[0] + "\t" + f[1] + "\t" + f[2] + "\t" + f[3] + "\t" + f[4] + "\n";
  }
  ASSERT_GT(switched, 0) << "every recorded pass already runs gemm: the check could not fail";
  std::ofstream(other_cache) << rewritten;
  setenv("ZDEPTH_KERNEL_CACHE", other_cache.c_str(), 1);
  const Outcome resumed = RunProgram(kTrain, Args(out, {"--resume"}), out + ".resume.log");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_TRUE(ReadFile(Latest(out)) == ReadFile(Latest(reference)))
      << "the resumed run's latest.ckpt differs from the uninterrupted run's (" << switched
      << " recorded passes have another kernel in the resumed run's cache)";
}

// --precision bf16 (src/nn/conv_precision.h): the run learns as the fp32 one does (the same
// bound on its validation loss against the untrained networks), computes other numbers than
// fp32 (it is not silently fp32), and a killed bf16 run resumes bit-identically.
TEST_F(TrainingEndToEnd, ABf16RunLearnsAndResumesBitIdentically) {
  const std::string out = root_ + "/bf16";
  const Outcome run = RunProgram(kTrain, Args(out, {"--precision", "bf16"}), out + ".log");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("precision: bf16"), std::string::npos) << run.output;
  const Outcome& untrained = Untrained();
  ASSERT_EQ(untrained.code, 0) << untrained.output;
  const double before = LastValidationTotal(ReadFile(root_ + "/untrained/val.csv"));
  const double after = LastValidationTotal(ReadFile(out + "/val.csv"));
  std::printf("validation L_total: untrained %.4f, after %d bf16 steps %.4f\n", before, kSteps, after);
  EXPECT_LT(after, 0.85 * before);
  ASSERT_EQ(Reference().code, 0);
  EXPECT_NE(LossColumns(ReadFile(out + "/log.csv")), LossColumns(ReadFile(root_ + "/reference/log.csv")));

  const std::string killed = root_ + "/bf16_killed";
  const pid_t pid = Spawn(kTrain, Args(killed, {"--precision", "bf16"}), killed + ".log");
  const auto start = std::chrono::steady_clock::now();
  while (CheckpointStep(Latest(killed)) < kSaveEvery &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(600))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  kill(pid, SIGKILL);
  WaitFor(pid);
  ASSERT_GE(CheckpointStep(Latest(killed)), kSaveEvery);
  ASSERT_LT(CheckpointStep(Latest(killed)), kSteps) << "the run ended before the kill; nothing was resumed";
  const Outcome resumed = RunProgram(kTrain, Args(killed, {"--precision", "bf16", "--resume"}), killed + ".resume.log");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_TRUE(ReadFile(Latest(killed)) == ReadFile(Latest(out)))
      << "the resumed bf16 run's latest.ckpt differs from the uninterrupted one's";
  EXPECT_EQ(LossColumns(ReadFile(killed + "/log.csv")), LossColumns(ReadFile(out + "/log.csv")));
}

TEST_F(TrainingEndToEnd, MaxStepsZeroSavesTheInitialWeights) {
  const std::string out = root_ + "/untrained";
  const Outcome& o = Untrained();
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(CheckpointStep(Latest(out)), 0);
  // The same Glorot draw as a fresh trainer with the run's seed.
  TrainerOptions t;
  t.depth = nn::DepthNetConfig::Tiny();
  t.confidence = nn::ConfidenceNetConfig::Tiny();
  t.seed = 5;
  Trainer fresh(t);
  nn::DepthNet<float> d(nn::DepthNetConfig::Tiny());
  nn::ConfidenceNet<float> c(nn::ConfidenceNetConfig::Tiny());
  nn::LoadCheckpoint(Latest(out), {{"depthnet", d.config().Describe(), &d.parameters(), nullptr},
                                   {"confidencenet", c.config().Describe(), &c.parameters(), nullptr}});
  EXPECT_EQ(0, std::memcmp(d.parameters().values(), fresh.depth_net().parameters().values(), d.parameter_count() * 4));
  EXPECT_EQ(0, std::memcmp(c.parameters().values(), fresh.confidence_net().parameters().values(),
                           c.parameter_count() * 4));
}

TEST_F(TrainingEndToEnd, NonFiniteStepsAreSkippedAndStopTheRun) {
  const std::string out = root_ + "/diverged";
  const Outcome o = RunProgram(kTrain, Args(out, {"--learning_rate", "10", "--max_nonfinite_steps", "3"}), out + ".log");
  EXPECT_EQ(o.code, 1) << o.output;
  EXPECT_NE(o.output.find("skipped: "), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("3 non-finite steps in a row (--max_nonfinite_steps 3)"), std::string::npos) << o.output;
  EXPECT_LT(CheckpointStep(Latest(out)), kSteps);  // the last checkpoint, if any, is an earlier one
}

TEST_F(TrainingEndToEnd, PredictWritesMonodepthsFormats) {
  const Outcome& reference = Reference();
  ASSERT_EQ(reference.code, 0) << reference.output;
  const std::string ckpt = Latest(root_ + "/reference"), out = root_ + "/predicted";
  const Outcome o = RunProgram(kPredict,
                        {"--checkpoint", ckpt, "--data_path", world_.root, "--filenames_file", world_.val_list, "--out",
                         out, "--focal", "720", "--baseline", "0.54", "--threads", "1"},
                        out + ".log");
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("images/s"), std::string::npos);
  const kitti::NpyFloatStack disp = kitti::ReadNpyFloatStack(out + "/disparities.npy");
  const kitti::NpyFloatStack pp = kitti::ReadNpyFloatStack(out + "/disparities_pp.npy");
  const kitti::NpyFloatStack conf = kitti::ReadNpyFloatStack(out + "/confidences.npy");
  const kitti::NpyFloatStack depth = kitti::ReadNpyFloatStack(out + "/depths.npy");
  const kitti::NpyFloatStack pm = kitti::ReadNpyFloatStack(out + "/pm_confidences.npy");
  for (const kitti::NpyFloatStack* s : {&disp, &pp, &conf, &depth, &pm}) {
    EXPECT_EQ(s->count, 2);
    EXPECT_EQ(s->height, 128);
    EXPECT_EQ(s->width, 256);
  }
  for (std::size_t i = 0; i < disp.data.size(); ++i) {
    ASSERT_GT(disp.data[i], 0.0f);
    ASSERT_LT(disp.data[i], 0.3f);  // DepthNet's 0.3 sigmoid
    ASSERT_GE(conf.data[i], 0.0f);
    ASSERT_LE(conf.data[i], 1.0f);
    ASSERT_GE(pm.data[i], 0.0f);  // 1 - l with l in (0, 1]
    ASSERT_LT(pm.data[i], 1.0f);
    // Depth in metres from the fraction of the original 320 px width.
    ASSERT_NEAR(depth.data[i], 720 * 0.54 / (disp.data[i] * 320), 1e-5 * depth.data[i]);
  }
  // <index>_<stem>_{disp,conf,depth}.png per image.
  for (int k = 0; k < 2; ++k)
    for (const char* kind : {"_disp.png", "_conf.png", "_depth.png"}) {
      const std::string f = out + "/00000" + std::to_string(k) + "_" +
                            fs::path(world_.entries[k].left).stem().string() + kind;
      EXPECT_TRUE(fs::exists(f)) << f;
    }

  // The mirrored images through predict, then monodepth's post-processing by hand.
  std::vector<std::string> args = {"--checkpoint", ckpt, "--out", out + "/mirrored", "--threads", "1", "--image"};
  for (int k = 0; k < 2; ++k) {
    Image left = LoadImageFile(world_.root + "/" + world_.entries[k].left, "left");
    MirrorHorizontally(&left);
    const std::string path = root_ + "/mirrored_" + std::to_string(k) + ".png";
    cv::imwrite(path, ToMat8U(left));
    args.push_back(path);
  }
  const Outcome m = RunProgram(kPredict, args, out + ".mirrored.log");
  ASSERT_EQ(m.code, 0) << m.output;
  const kitti::NpyFloatStack flipped = kitti::ReadNpyFloatStack(out + "/mirrored/disparities.npy");
  const std::size_t plane = 128 * 256;
  std::vector<float> expected(plane);
  for (int k = 0; k < 2; ++k) {
    PostProcessDisparity(disp.data.data() + k * plane, flipped.data.data() + k * plane, 128, 256, expected.data());
    for (std::size_t i = 0; i < plane; ++i) ASSERT_NEAR(pp.data[k * plane + i], expected[i], 2e-4) << k << " " << i;
  }
}

TEST_F(TrainingEndToEnd, BadInputIsAClearErrorAndANonZeroExit) {
  const std::string out = root_ + "/bad";
  fs::create_directories(out);
  const std::string garbage = world_.root + "/garbage_files.txt";
  fs::create_directories(world_.root + "/junk/image_02/data");
  std::ofstream(world_.root + "/junk/image_02/data/0.png") << "not an image";
  std::ofstream(garbage) << "junk/image_02/data/0.png junk/image_02/data/0.png\n"
                            "junk/image_02/data/0.png junk/image_02/data/0.png\n";
  const std::string missing = world_.root + "/missing_files.txt";
  std::ofstream(missing) << world_.entries[0].left << " nowhere/image_03/data/1.png\n";
  struct Case {
    std::vector<std::string> extra;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{"--filenames_file", root_ + "/none.txt"}, "none.txt"},
      {{"--filenames_file", missing}, "line 1: image '" + world_.root + "/nowhere/image_03/data/1.png' does not exist"},
      {{"--filenames_file", garbage}, "junk/image_02/data/0.png"},
      {{"--input_width", "300"}, "--input_width 300 --input_height 128: both must be positive multiples of 128"},
      {{"--net", "huge"}, "--net must be 'paper', 'half', 'quarter' or 'tiny', not 'huge'"},
      {{"--lr_schedule", "cosine"}, "--lr_schedule must be 'paper' or 'monodepth', not 'cosine'"},
      {{"--loss", "l2"}, "--loss must be 'zncc', 'l1' or 'ssim_l1', not 'l2'"},
      {{"--loss", "l1", "--w_p", "0.5"}, "--loss l1 is Eq. 2 with w_p = 0"},
      {{"--loss", "ssim_l1", "--w_v", "2"}, "--w_v does not apply"},
      {{"--batch_size", "0"}, "--batch_size must be >= 1, got 0"},
      {{"--batch_size", "8"}, "has 6 pairs, fewer than one batch of 8"},
      {{"--patch_sizes", "5,5,7"}, "need 4 sizes, got 3"},
      {{"--patch_sizes", "5,5,8,9"}, "patch"},
      {{"--learning_rate", "-1"}, "--learning_rate must be a finite number > 0"},
      {{"--resume"}, "--resume: no checkpoint"},
      {{"--precision", "fp16"}, "--precision must be 'fp32' or 'bf16', not 'fp16'"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string dir = out + "/" + std::to_string(k);
    const Outcome o = RunProgram(kTrain, Args(dir, cases[k].extra), dir + ".log");
    EXPECT_EQ(o.code, 1) << o.output;
    EXPECT_NE(o.output.find("train: error: "), std::string::npos) << o.output;
    EXPECT_NE(o.output.find(cases[k].needle), std::string::npos) << "expected '" << cases[k].needle << "' in\n" << o.output;
  }

  // An incompatible checkpoint: the reference run's folder with another net or batch size.
  ASSERT_EQ(Reference().code, 0);
  const std::string copy = out + "/copy";
  fs::create_directories(copy);
  fs::copy(root_ + "/reference", copy, fs::copy_options::recursive);
  for (const auto& [extra, needle] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--resume", "--net", "half"}, "was made with --net tiny, this run has --net half"},
           {{"--resume", "--seed", "6"}, "was made with --seed 5, this run has --seed 6"},
           {{"--resume", "--precision", "bf16"}, "was made with --precision fp32, this run has --precision bf16"},
           {{}, "exists: pass --resume"}}) {
    const Outcome o = RunProgram(kTrain, Args(copy, extra), out + "/copy.log");
    EXPECT_EQ(o.code, 1) << o.output;
    EXPECT_NE(o.output.find(needle), std::string::npos) << o.output;
  }
  EXPECT_TRUE(ReadFile(Latest(copy)) == ReadFile(Latest(root_ + "/reference")));  // untouched

  // predict: missing, corrupt and foreign checkpoints; no input.
  std::string bytes = ReadFile(Latest(copy));
  bytes[bytes.size() / 2] ^= 0x20;
  std::ofstream(out + "/corrupt.ckpt", std::ios::binary) << bytes;
  nn::DepthNet<float> d(nn::DepthNetConfig::Tiny());
  nn::ConfidenceNet<float> c(nn::ConfidenceNetConfig::Tiny());
  nn::SaveCheckpoint(out + "/foreign.ckpt", {{"depthnet", d.config().Describe(), &d.parameters(), nullptr},
                                             {"confidencenet", c.config().Describe(), &c.parameters(), nullptr}});
  const std::string image = world_.root + "/" + world_.entries[0].left;
  for (const auto& [args, needle] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--checkpoint", out + "/none.ckpt", "--image", image}, "cannot open checkpoint"},
           {{"--checkpoint", out + "/corrupt.ckpt", "--image", image}, "hash mismatch"},
           {{"--checkpoint", out + "/foreign.ckpt", "--image", image}, "holds no training-run record"},
           {{"--checkpoint", Latest(copy)}, "nothing to predict"},
           {{"--checkpoint", Latest(copy), "--image", out + "/none.png"}, "image '" + out + "/none.png' does not exist"},
           {{"--checkpoint", Latest(copy), "--image", image, "--focal", "700"}, "--focal and --baseline must both"}}) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", out + "/predict"});
    const Outcome o = RunProgram(kPredict, a, out + "/predict.log");
    EXPECT_EQ(o.code, 1) << o.output;
    EXPECT_NE(o.output.find("predict: error: "), std::string::npos) << o.output;
    EXPECT_NE(o.output.find(needle), std::string::npos) << "expected '" << needle << "' in\n" << o.output;
  }
}

}  // namespace
}  // namespace zdepth
