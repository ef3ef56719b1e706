// The run record stored in training checkpoints (src/training/run_state.h), the resume
// compatibility check, and the logs' truncation on resume (src/training/csv_log.h).

#include "src/training/run_state.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"
#include "src/training/csv_log.h"
#include "src/training/training_options.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

TEST(RunRecord, RoundTripsEveryFieldExactly) {
  RunRecord r;
  r.state.step = 1234;
  r.state.loader = {7, 3};
  r.state.skipped_steps = 2;
  r.state.consecutive_skipped = 1;
  r.state.best_val_loss = 0.1 + 1e-17 * 3;  // needs all 17 digits
  r.state.best_step = 1000;
  r.options = {{"net", "half"}, {"seed", "9"}};
  const RunRecord back = DecodeRunRecord(EncodeRunRecord(r), "x.ckpt");
  EXPECT_EQ(back.state.step, 1234);
  EXPECT_EQ(back.state.loader, (LoaderState{7, 3}));
  EXPECT_EQ(back.state.skipped_steps, 2);
  EXPECT_EQ(back.state.consecutive_skipped, 1);
  EXPECT_EQ(back.state.best_val_loss, r.state.best_val_loss);
  EXPECT_EQ(back.state.best_step, 1000);
  EXPECT_EQ(back.options, r.options);
  // No validation yet: the best loss is +infinity and survives the text form.
  EXPECT_TRUE(std::isinf(DecodeRunRecord(EncodeRunRecord(RunRecord{}), "y").state.best_val_loss));
}

TEST(RunRecord, RejectsTextThatIsNoRecordOrIsIncomplete) {
  try {
    DecodeRunRecord("", "plain.ckpt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plain.ckpt' holds no training-run record"), std::string::npos) << e.what();
  }
  std::string text = EncodeRunRecord(RunRecord{});
  const std::string without_step = text.substr(0, text.find("state.step")) + text.substr(text.find("state.epoch"));
  EXPECT_THROW(DecodeRunRecord(without_step, "a"), InputError);
  const std::size_t at = text.find("state.batch=0");
  EXPECT_THROW(DecodeRunRecord(text.replace(at, 13, "state.batch=x"), "a"), InputError);
}

TEST(RunRecord, NamesTheFirstDifferingOption) {
  TrainingOptions a;
  a.filenames_file = "train.txt";
  TrainingOptions b = a;
  EXPECT_EQ(CompareRunOptions(RunDefiningOptions(a, 10), RunDefiningOptions(b, 10), "c.ckpt"), "");
  b.batch_size = 8;
  EXPECT_EQ(CompareRunOptions(RunDefiningOptions(a, 10), RunDefiningOptions(b, 10), "c.ckpt"),
            "checkpoint 'c.ckpt' was made with --batch_size 4, this run has --batch_size 8");
  // Another list size (the epoch order depends on it) is incompatible too.
  EXPECT_NE(CompareRunOptions(RunDefiningOptions(a, 10), RunDefiningOptions(a, 11), "c.ckpt"), "");
  // Run-control flags (threads, logging, intervals) may change on resume.
  b = a;
  b.threads = 1;
  b.log_every_steps = 7;
  b.save_every_steps = 3;
  EXPECT_EQ(CompareRunOptions(RunDefiningOptions(a, 10), RunDefiningOptions(b, 10), "c.ckpt"), "");
}

// --precision came after the first checkpoints: a record without it ran fp32, so such a run
// resumes in fp32 and refuses bf16.
TEST(RunRecord, ACheckpointWithoutAPrecisionRanFp32) {
  TrainingOptions a;
  a.filenames_file = "train.txt";
  std::map<std::string, std::string> old = RunDefiningOptions(a, 10);
  ASSERT_EQ(old.at("precision"), "fp32");
  old.erase("precision");
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(a, 10), "c.ckpt"), "");
  TrainingOptions b = a;
  b.precision = nn::ConvPrecision::kBf16;
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(b, 10), "c.ckpt"),
            "checkpoint 'c.ckpt' was made with --precision fp32, this run has --precision bf16");
  EXPECT_EQ(CompareRunOptions(RunDefiningOptions(b, 10), RunDefiningOptions(a, 10), "c.ckpt"),
            "checkpoint 'c.ckpt' was made with --precision bf16, this run has --precision fp32");
}

// --appearance_weights (issue 25's diagnostic, not the paper's loss): one map of the input
// size with finite weights >= 0, never with the augmentation's flips, and part of the run
// record, a checkpoint without it having run without weights.
// The smallest valid options the run-record tests change one flag of.
TrainingOptions SmallRun() {
  TrainingOptions o;
  o.filenames_file = "train.txt";
  o.out = "out";
  o.input_width = o.input_height = 128;
  return o;
}

// --hints: 2 maps per training pair at the input size, checked on load; part of the run record
// (a checkpoint without the keys ran without hints); its weight must be > 0; works with the
// augmentation (the loader flips the hints with their pair).
TEST(Hints, CheckedOnLoadAndPartOfTheRunRecord) {
  const std::string path = (fs::temp_directory_path() / ("hints_" + std::to_string(getpid()) + ".npy")).string();
  kitti::NpyFloatStack stack;
  stack.count = 4;  // 2 pairs
  stack.height = 2;
  stack.width = 3;
  stack.data.assign(24, 0.05f);
  kitti::WriteNpyFloatStack(path, stack);
  EXPECT_EQ(LoadHints(path, 2, 3, 2), stack.data);
  EXPECT_THROW(LoadHints(path, 3, 3, 2), std::invalid_argument);  // another list
  EXPECT_THROW(LoadHints(path, 2, 2, 3), std::invalid_argument);  // another input size
  for (float bad : {-1.0f, std::nanf("")}) {
    stack.data[7] = bad;
    kitti::WriteNpyFloatStack(path, stack);
    EXPECT_THROW(LoadHints(path, 2, 3, 2), std::invalid_argument) << bad;
  }
  fs::remove(path);

  const TrainingOptions a = SmallRun();
  TrainingOptions b = a;
  b.hints = path;
  EXPECT_EQ(ValidateTrainingOptions(b), "");
  b.hint_weight = 0.0;
  EXPECT_NE(ValidateTrainingOptions(b).find("--hint_weight"), std::string::npos);
  b.hint_weight = 1.0;
  std::map<std::string, std::string> old = RunDefiningOptions(a, 10);
  old.erase("hints");
  old.erase("hint_weight");
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(a, 10), "c.ckpt"), "");
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(b, 10), "c.ckpt"),
            "checkpoint 'c.ckpt' was made with --hints none, this run has --hints " + path);
  b.hint_weight = 10.0;
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(b, 10), "c.ckpt"),
            "checkpoint 'c.ckpt' was made with --hint_weight 1, this run has --hint_weight 10");
  b.hint_weight = 1.0;
  b.hint_mask = false;
  old.erase("hint_mask");
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(b, 10), "c.ckpt"),
            "checkpoint 'c.ckpt' was made with --hint_mask true, this run has --hint_mask false");
}

TEST(AppearanceWeights, CheckedOnLoadAndPartOfTheRunRecord) {
  const std::string path = (fs::temp_directory_path() / ("weights_" + std::to_string(getpid()) + ".npy")).string();
  kitti::NpyFloatStack stack;
  stack.count = 1;
  stack.height = 2;
  stack.width = 3;
  stack.data = {1, 1, 100, 0, 1, 1};
  kitti::WriteNpyFloatStack(path, stack);
  EXPECT_EQ(LoadInputMap("--appearance_weights", path, 3, 2), stack.data);
  EXPECT_THROW(LoadInputMap("--appearance_weights", path, 2, 3), std::invalid_argument);
  for (float bad : {-1.0f, std::nanf("")}) {
    stack.data[4] = bad;
    kitti::WriteNpyFloatStack(path, stack);
    EXPECT_THROW(LoadInputMap("--appearance_weights", path, 3, 2), std::invalid_argument) << bad;
  }
  fs::remove(path);

  const TrainingOptions a = SmallRun();
  TrainingOptions b = a;
  b.appearance_weights = path;
  EXPECT_NE(ValidateTrainingOptions(b).find("--augment=false"), std::string::npos);
  b.augment = false;
  EXPECT_EQ(ValidateTrainingOptions(b), "");
  std::map<std::string, std::string> old = RunDefiningOptions(a, 10);
  old.erase("appearance_weights");
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(a, 10), "c.ckpt"), "");
  b.augment = true;
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(b, 10), "c.ckpt"),
            "checkpoint 'c.ckpt' was made with --appearance_weights none, this run has --appearance_weights " + path);
  EXPECT_NE(CompareRunOptions(RunDefiningOptions(b, 10), RunDefiningOptions(a, 10), "c.ckpt"), "");
  // --target_disparity the same way, and its weight must be > 0.
  TrainingOptions c = a;
  c.target_disparity = path;
  EXPECT_NE(ValidateTrainingOptions(c).find("--target_disparity needs --augment=false"), std::string::npos);
  c.augment = false;
  c.target_weight = 0.0;
  EXPECT_NE(ValidateTrainingOptions(c).find("--target_weight"), std::string::npos);
  old = RunDefiningOptions(a, 10);
  old.erase("target_disparity");
  old.erase("target_weight");
  EXPECT_EQ(CompareRunOptions(old, RunDefiningOptions(a, 10), "c.ckpt"), "");
  c.target_weight = 10.0;
  EXPECT_NE(CompareRunOptions(old, RunDefiningOptions(c, 10), "c.ckpt"), "");
}

TEST(CsvLog, AResumedLogKeepsTheRowsUpToTheCheckpointStep) {
  const std::string path = (fs::temp_directory_path() / ("zdepth_log_" + std::to_string(getpid()) + ".csv")).string();
  {
    CsvLog log(path, {"step", "a", "b"}, false, 0);
    for (int s = 1; s <= 5; ++s) log.Append({double(s), 0.5 * s, s == 3 ? NAN : 1.0});
  }
  std::ofstream(path, std::ios::app) << "6,3";  // a row cut short by a kill
  CsvLog resumed(path, {"step", "a", "b"}, true, 4);
  ASSERT_EQ(resumed.rows().size(), 4u);
  EXPECT_TRUE(std::isnan(resumed.Column("b")[2]));  // the empty cell
  resumed.Append({5, 2.5, 1});
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "step,a,b\n1,0.5,1\n2,1,1\n3,1.5,\n4,2,1\n5,2.5,1\n");
  EXPECT_THROW(CsvLog(path, {"step", "other"}, true, 4), std::runtime_error);  // another header
  fs::remove(path);
}

}  // namespace
}  // namespace zdepth
