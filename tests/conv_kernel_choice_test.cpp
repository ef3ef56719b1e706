// The measured kernel choice (src/nn/conv_kernel_choice.h, issue 28): the fastest candidate
// is kept and never measured again, installed and forced kernels win, the cache file is read
// back per machine, the run record carries the choices; and every candidate kernel of every
// pass computes what the double reference loops compute, so that a choice changes speed and
// rounding only.

#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "src/common/uniform_values.h"
#include "src/nn/conv2d.h"
#include "src/nn/conv2d_reference.h"
#include "src/nn/conv_kernel_choice.h"
#include "src/nn/upsample.h"
#include "src/training/run_state.h"
#include "tests/scaled_error.h"

namespace zdepth::nn {
namespace {

namespace fs = std::filesystem;

// Every test starts from no choice, the measured policy and no cache, and leaves the same.
class KernelChoiceTest : public ::testing::Test {
 protected:
  void SetUp() override { Reset(); }
  void TearDown() override { Reset(); }
  static void Reset() {
    SetKernelPolicy(KernelPolicy::kMeasured);
    for (ConvPass p : {ConvPass::kForward, ConvPass::kWeightGradient, ConvPass::kInputGradient,
                       ConvPass::kUpsampledFused})
      ForceConvKernel(p, std::nullopt);
    setenv("ZDEPTH_KERNEL_CACHE", "none", 1);
    KernelChoices::Global().Clear();
  }
};

const Conv2dShape kShape = Conv2dShape::Make(4, 32, 64, 128, 64, 3, 1, Activation::kElu);
const std::vector<ConvKernel> kThree = {ConvKernel::kGemm, ConvKernel::kRowsDirect, ConvKernel::kRowsIm2col};

// A timer with fixed seconds per kernel, counting its calls.
struct FakeTimer {
  std::map<ConvKernel, double> seconds;
  int calls = 0;
  PassTimer Get() {
    return [this](const Conv2dShape&, ConvPass, ConvKernel k) {
      ++calls;
      return seconds.at(k);
    };
  }
};

PassTimer Forbidden() {
  return [](const Conv2dShape& s, ConvPass, ConvKernel) -> double {
    ADD_FAILURE() << "measured " << s.ToString() << " although the choice was known";
    return 0.0;
  };
}

TEST_F(KernelChoiceTest, TheFastestCandidateIsKeptAndMeasuredOnce) {
  FakeTimer timer{{{ConvKernel::kGemm, 3e-3}, {ConvKernel::kRowsDirect, 1e-3}, {ConvKernel::kRowsIm2col, 2e-3}}};
  KernelChoices& choices = KernelChoices::Global();
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kForward, kThree, ConvKernel::kGemm, timer.Get()), ConvKernel::kRowsDirect);
  EXPECT_EQ(timer.calls, 3);
  // Known now: the same answer without a measurement, whatever the timer would say.
  timer.seconds[ConvKernel::kGemm] = 1e-9;
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kForward, kThree, ConvKernel::kGemm, timer.Get()), ConvKernel::kRowsDirect);
  EXPECT_EQ(timer.calls, 3);
  EXPECT_EQ(choices.measured_keys(), 1);
  // Another pass of the same shape is another key.
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kWeightGradient, kThree, ConvKernel::kGemm, timer.Get()), ConvKernel::kGemm);
  EXPECT_EQ(timer.calls, 6);
  const std::map<std::string, std::string> snapshot = choices.Snapshot();
  EXPECT_EQ(snapshot, (std::map<std::string, std::string>{{KernelKey(kShape, ConvPass::kForward), "rows_direct"},
                                                          {KernelKey(kShape, ConvPass::kWeightGradient), "gemm"}}));
}

TEST_F(KernelChoiceTest, ATieGoesToTheEarlierCandidate) {
  FakeTimer timer{{{ConvKernel::kGemm, 2e-3}, {ConvKernel::kRowsDirect, 1e-3}, {ConvKernel::kRowsIm2col, 1e-3}}};
  EXPECT_EQ(KernelChoices::Global().Choose(kShape, ConvPass::kForward, kThree, ConvKernel::kRowsIm2col, timer.Get()),
            ConvKernel::kRowsDirect);
}

TEST_F(KernelChoiceTest, InstalledAndForcedKernelsWinWithoutAMeasurement) {
  KernelChoices& choices = KernelChoices::Global();
  choices.Install({{KernelKey(kShape, ConvPass::kForward), "rows_im2col"}});
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kForward, kThree, ConvKernel::kGemm, Forbidden()), ConvKernel::kRowsIm2col);
  // A forced kernel wins over the installed one where it applies, and is ignored where not.
  ForceConvKernel(ConvPass::kForward, ConvKernel::kGemm);
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kForward, kThree, ConvKernel::kRowsDirect, Forbidden()), ConvKernel::kGemm);
  ForceConvKernel(ConvPass::kForward, ConvKernel::kBlocked);
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kForward, kThree, ConvKernel::kRowsDirect, Forbidden()),
            ConvKernel::kRowsIm2col);
  // What ran is what a checkpoint records.
  EXPECT_EQ(choices.Snapshot().at(KernelKey(kShape, ConvPass::kForward)), "rows_im2col");
  EXPECT_THROW(choices.Install({{KernelKey(kShape, ConvPass::kForward), "winograd9000"}}), std::invalid_argument);
}

TEST_F(KernelChoiceTest, TheRulesPolicyReturnsTheRuleAndRecordsIt) {
  SetKernelPolicy(KernelPolicy::kRules);
  KernelChoices& choices = KernelChoices::Global();
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kInputGradient, kThree, ConvKernel::kRowsIm2col, Forbidden()),
            ConvKernel::kRowsIm2col);
  // The rule follows the layout of each call (tests switch layouts), not an earlier answer.
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kInputGradient, kThree, ConvKernel::kGemm, Forbidden()), ConvKernel::kGemm);
  EXPECT_EQ(choices.Snapshot().at(KernelKey(kShape, ConvPass::kInputGradient)), "gemm");
  EXPECT_EQ(choices.measured_keys(), 0);
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(KernelChoiceTest, TheCacheIsReadBackForThisMachineOnly) {
  const fs::path dir = fs::temp_directory_path() / ("zdepth_kernel_cache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path path = dir / "sub" / "conv_kernels.tsv";
  setenv("ZDEPTH_KERNEL_CACHE", path.c_str(), 1);
  KernelChoices& choices = KernelChoices::Global();
  FakeTimer timer{{{ConvKernel::kGemm, 3e-3}, {ConvKernel::kRowsDirect, 2e-3}, {ConvKernel::kRowsIm2col, 1e-3}}};
  ASSERT_EQ(choices.Choose(kShape, ConvPass::kForward, kThree, ConvKernel::kGemm, timer.Get()), ConvKernel::kRowsIm2col);
  // One line: machine, pass, shape, kernel, every candidate's seconds.
  const std::string written = ReadFile(path);
  const std::string machine = KernelMachineKey(omp_get_max_threads());
  EXPECT_EQ(written.rfind(machine + "\tforward\t" + kShape.ToString() + "\trows_im2col\tgemm:0.003,rows_direct:0.002,"
                          "rows_im2col:0.001\n", 0), 0u) << written;
  EXPECT_EQ(std::count(written.begin(), written.end(), '\n'), 1);

  // A new process (Clear) takes it from the file, without measuring.
  choices.Clear();
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kForward, kThree, ConvKernel::kGemm, Forbidden()), ConvKernel::kRowsIm2col);
  EXPECT_EQ(choices.measured_keys(), 0);

  // Another machine's line (another thread count) and a broken line are not choices here.
  {
    std::ofstream out(path, std::ios::app);
    out << KernelMachineKey(omp_get_max_threads() + 7) << "\tdW\t" << kShape.ToString() << "\tgemm\tgemm:1\n";
    out << "not a choice\n";
  }
  choices.Clear();
  FakeTimer second{{{ConvKernel::kGemm, 3e-3}, {ConvKernel::kRowsDirect, 1e-3}, {ConvKernel::kRowsIm2col, 2e-3}}};
  EXPECT_EQ(choices.Choose(kShape, ConvPass::kWeightGradient, kThree, ConvKernel::kGemm, second.Get()),
            ConvKernel::kRowsDirect);
  EXPECT_EQ(second.calls, 3);
  fs::remove_all(dir);
}

TEST_F(KernelChoiceTest, TheRunRecordCarriesTheChoices) {
  RunRecord record;
  record.options["loss"] = "zncc";
  record.kernels[KernelKey(kShape, ConvPass::kForward)] = "blocked";
  record.kernels[KernelKey(kShape, ConvPass::kUpsampledFused)] = "fused";
  const RunRecord back = DecodeRunRecord(EncodeRunRecord(record), "test");
  EXPECT_EQ(back.kernels, record.kernels);
  EXPECT_EQ(back.options, record.options);
  // A record from before issue 28 has none.
  std::string old = EncodeRunRecord(RunRecord{record.options, {}, {}});
  EXPECT_TRUE(DecodeRunRecord(old, "test").kernels.empty());
}

// ---- every candidate against the reference -----------------------------------------------

struct Case {
  int batch, ci, h, w, co, k, stride;
};

// Relative error bound of a float pass against the double reference (nn_conv2d_test.cpp's).
constexpr double kBound = 2e-6;

// One pass of s run with the production dispatch while `pass` is forced to `kernel`; the
// other passes take the rules. Returns the worst scaled error of that pass's outputs.
double PassError(const Conv2dShape& s, ConvPass pass, ConvKernel kernel, double weight_offset = 0.0) {
  std::mt19937 rng(77 + s.in_width + s.kernel);
  const auto in = UniformValues(s.in_count(), -1.0, 1.0, &rng);
  auto w = UniformValues(s.weight_count(), -0.3, 0.3, &rng);
  const auto b = UniformValues(s.out_channels, -0.2, 0.2, &rng);
  const auto dout = UniformValues(s.out_count(), -1.0, 1.0, &rng);
  std::vector<double> out_ref(s.out_count()), g_ref = dout, din_ref(s.in_count()), dw_ref(s.weight_count()),
      db_ref(s.out_channels);
  Conv2dForwardReference(s, in.data(), w.data(), b.data(), out_ref.data());
  Conv2dBackwardReference(s, in.data(), w.data(), out_ref.data(), g_ref.data(), din_ref.data(), false, dw_ref.data(),
                          db_ref.data());
  w[0] += weight_offset;  // the negative control: the float side computes with another weight
  const auto inf = ToFloat(in), wf = ToFloat(w), bf = ToFloat(b);
  ConvWorkspace ws;
  SetKernelPolicy(KernelPolicy::kRules);
  ForceConvKernel(pass, kernel);
  std::vector<float> out(s.out_count()), g = ToFloat(dout), din(s.in_count()), dw(s.weight_count()), db(s.out_channels);
  Conv2dForward<float>(s, inf.data(), wf.data(), bf.data(), out.data(), &ws);
  Conv2dBackward<float>(s, inf.data(), wf.data(), out.data(), g.data(), din.data(), false, dw.data(), db.data(), &ws);
  ForceConvKernel(pass, std::nullopt);
  EXPECT_EQ(KernelChoices::Global().Snapshot().at(KernelKey(s, pass)), ConvKernelName(kernel))
      << "the forced kernel did not run";
  if (pass == ConvPass::kForward) return ScaledError(out, out_ref);
  if (pass == ConvPass::kWeightGradient) return ScaledError(dw, dw_ref);
  return ScaledError(din, din_ref);
}

// The layer classes of DepthNet and ConfidenceNet at small sizes: the 7x7 / 5x5 stride-2
// encoder heads (3 input channels), 3x3 stride 1 and 2 at 16 to 64 channels, the 2-channel
// disparity heads, wide rows (> 128 columns) and rows of 8 to 64 columns.
const Case kCases[] = {
    {2, 3, 16, 160, 16, 7, 2}, {1, 16, 12, 80, 32, 5, 2}, {2, 32, 8, 64, 32, 3, 1}, {1, 32, 10, 34, 64, 3, 2},
    {2, 64, 6, 16, 32, 3, 1},  {1, 18, 8, 144, 16, 3, 1}, {2, 16, 8, 96, 2, 3, 1},  {1, 48, 4, 8, 64, 3, 1},
};

TEST_F(KernelChoiceTest, EveryCandidateOfEveryPassMatchesTheReference) {
  int checked = 0;
  for (const Case& c : kCases) {
    const Conv2dShape s = Conv2dShape::Make(c.batch, c.ci, c.h, c.w, c.co, c.k, c.stride, Activation::kElu);
    for (ConvPass pass : {ConvPass::kForward, ConvPass::kWeightGradient, ConvPass::kInputGradient}) {
      for (ConvKernel kernel : ConvKernelCandidates(s, pass)) {
        SCOPED_TRACE(KernelKey(s, pass) + " with " + ConvKernelName(kernel));
        EXPECT_LT(PassError(s, pass, kernel), kBound);
        ++checked;
      }
    }
  }
  // The SIMD builds have 2 to 4 candidates per pass; the portable build one (im2col + GEMM).
  EXPECT_GE(checked, 3 * static_cast<int>(std::size(kCases)));
}

TEST_F(KernelChoiceTest, ControlAWrongWeightFailsTheSameCheck) {
  const Case c = kCases[2];
  const Conv2dShape s = Conv2dShape::Make(c.batch, c.ci, c.h, c.w, c.co, c.k, c.stride, Activation::kElu);
  for (ConvPass pass : {ConvPass::kForward, ConvPass::kInputGradient}) {
    const ConvKernel kernel = ConvKernelCandidates(s, pass).front();
    SCOPED_TRACE(KernelKey(s, pass) + " with " + ConvKernelName(kernel));
    EXPECT_GT(PassError(s, pass, kernel, 1e-3), kBound);
  }
}

TEST_F(KernelChoiceTest, BothUpconvCandidatesMatchTheReference) {
  // The conv of u = nearest_x2(x), x (2, 32, 8, 40): fused (where the build has it) and not.
  const Conv2dShape s = Conv2dShape::Make(2, 32, 16, 80, 16, 3, 1, Activation::kElu);
  std::mt19937 rng(5);
  const auto x = UniformValues(s.in_count() / 4, -1.0, 1.0, &rng);
  const auto w = UniformValues(s.weight_count(), -0.3, 0.3, &rng);
  const auto b = UniformValues(s.out_channels, -0.2, 0.2, &rng);
  std::vector<double> u(s.in_count()), out_ref(s.out_count());
  Upsample2xForward(x.data(), u.data(), static_cast<std::size_t>(s.batch) * s.in_channels, s.in_height / 2,
                    s.in_width / 2);
  Conv2dForwardReference(s, u.data(), w.data(), b.data(), out_ref.data());
  const auto xf = ToFloat(x), uf = ToFloat(u), wf = ToFloat(w), bf = ToFloat(b);
  for (ConvKernel kernel : ConvKernelCandidates(s, ConvPass::kUpsampledFused)) {
    SCOPED_TRACE(ConvKernelName(kernel));
    ForceConvKernel(ConvPass::kUpsampledFused, kernel);
    EXPECT_EQ(Conv2dUpsampledFused(s), kernel != ConvKernel::kUnfused);
    ConvWorkspace ws;
    std::vector<float> out(s.out_count());
    if (Conv2dUpsampledFused(s)) {
      Conv2dUpsampledForward(s, xf.data(), wf.data(), bf.data(), out.data(), &ws);
    } else {
      Conv2dForward<float>(s, uf.data(), wf.data(), bf.data(), out.data(), &ws);
    }
    EXPECT_LT(ScaledError(out, out_ref), kBound);
  }
}

}  // namespace
}  // namespace zdepth::nn
