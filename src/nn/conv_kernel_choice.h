#ifndef ZDEPTH_SRC_NN_CONV_KERNEL_CHOICE_H_
#define ZDEPTH_SRC_NN_CONV_KERNEL_CHOICE_H_

// Which kernel runs each float convolution pass (issue 28): chosen by measurement, once per
// layer shape and pass, instead of by CPU family.
//
// The first time a (shape, pass) is met, every kernel that applies to it (KernelApplies) is
// timed on scratch buffers of that shape with the process's thread count, and the fastest is
// kept for the rest of the process. Choices are cached in a file per CPU model, build and
// thread count, so the measuring is paid once per machine; a checkpoint records the choices
// its run trained with, and --resume installs them (pinned: never measured again), so a
// resumed run computes with the same kernels and stays bit-identical. Every candidate is
// correct for the shapes it applies to (tests/conv_kernel_choice_test.cpp checks each
// against the reference loops): a choice changes the speed and the float rounding, never the
// function.
//
// The policy (ZDEPTH_CONV_KERNELS, read once):
//   measured (default)   as above;
//   rules                the fixed table of conv2d.cpp (RuleKernel) in the active layout
//                        (ConvLayout, conv2d.h): deterministic across processes without a
//                        cache, what the test suite runs (tests/CMakeLists.txt);
// ZDEPTH_CONV_LAYOUT=rows|blocked, or SetConvLayout (tests, benchmarks), selects `rules`
// with that layout. ForceConvKernel pins one pass's kernel wherever it applies (tests).
//
// The cache: ZDEPTH_KERNEL_CACHE (a file path, or "none": no cache), else
// $XDG_CACHE_HOME/zdepth/conv_kernels.tsv, else $HOME/.cache/zdepth/conv_kernels.tsv. One
// line per choice, tab-separated:
//   machine  pass  shape  kernel  seconds of each candidate (name:seconds,...)
// with machine = "<CPU model> | <build ISA> | <threads> threads | kernels v<kKernelSetVersion>".
// Lines of other machines are kept as they are; an unreadable line is skipped with a warning.

#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "src/nn/conv2d.h"

namespace zdepth::nn {

enum class ConvPass { kForward, kWeightGradient, kInputGradient, kUpsampledFused };
// The float kernels (conv2d.cpp's routing table): kBlocked: the channel-blocked layout
// (conv_blocked.h: direct, Winograd, parity phases); kGemm: im2col + GEMM (conv2d_gemm.h);
// kRowsDirect / kRowsIm2col: the row kernels (conv_kernels.h) on the tensor rows in place / on
// an im2col matrix; kBlocked16: the blocked layout on blocks of 16 channels (conv_blocked.h,
// lanes16: AVX-512F builds). kBlocked / kBlocked16 are its direct kernels, kWinograd /
// kWinograd16 its Winograd passes (BlockedAlgorithm). For kUpsampledFused the candidates are kFused / kFused16
// (conv_blocked.h's pass that reads x, 8 or 16 lanes) and kUnfused (upsample, then the
// convolution's own measured passes).
enum class ConvKernel {
  kBlocked, kGemm, kRowsDirect, kRowsIm2col, kFused, kUnfused, kBlocked16, kFused16, kWinograd, kWinograd16
};

// Bumped whenever a kernel's speed changes enough to invalidate cached choices, or the
// candidates grow (2: kBlocked16 / kFused16, which a v1 cache entry never timed).
constexpr int kKernelSetVersion = 3;

const char* ConvPassName(ConvPass pass);     // "forward", "dW", "dL/din", "upsampled"
const char* ConvKernelName(ConvKernel kernel);  // "blocked", "gemm", "rows_direct", ...
bool ParseConvPass(const std::string& name, ConvPass* pass);
bool ParseConvKernel(const std::string& name, ConvKernel* kernel);

// The table key of a pass: the pass name and Conv2dShape::ToString().
std::string KernelKey(const Conv2dShape& s, ConvPass pass);

enum class KernelPolicy { kMeasured, kRules };
// SetKernelPolicy's, else `rules` where ConvLayoutIsExplicit, else ZDEPTH_CONV_KERNELS's.
KernelPolicy ActiveKernelPolicy();
// Overrides the policy (std::nullopt: back to the above); tests.
void SetKernelPolicy(std::optional<KernelPolicy> policy);

// The seconds `kernel` takes to run `pass` of s (the fastest of a few runs on scratch
// buffers: conv2d.cpp's TimePass; tests pass their own).
using PassTimer = std::function<double(const Conv2dShape& s, ConvPass pass, ConvKernel kernel)>;

// The kernels that can run `pass` of s in this build, the first one the fastest to try
// (defined with the routing, in conv2d.cpp).
std::vector<ConvKernel> ConvKernelCandidates(const Conv2dShape& s, ConvPass pass);

// The process's choices. Thread-safe; the measuring runs outside the lock (a measurement may
// itself ask for choices: the unfused upconv times the convolution's tuned passes).
class KernelChoices {
 public:
  // The kernel of (s, pass), in this order: a forced kernel among `candidates`; an installed
  // one among them; under `rules`, `rule`; the choice this process made before; the cache's entry for
  // this machine; the fastest candidate by `timer` (a tie goes to the earlier candidate),
  // then appended to the cache. `candidates` (non-empty) are the kernels that apply; the
  // kernel returned is one of them, or `rule` under `rules`. Every kernel returned is
  // remembered (never measured again); those returned outside a measurement (the passes that
  // ran) are recorded for Snapshot.
  ConvKernel Choose(const Conv2dShape& s, ConvPass pass, const std::vector<ConvKernel>& candidates, ConvKernel rule,
                    const PassTimer& timer);

  // Every (key, kernel name) Choose returned so far outside a measurement, and every installed
  // one (a run resumed twice keeps the pins of shapes it has not met yet): what a checkpoint
  // records (src/training/run_state.h), so that a resumed run installs the kernels it trained
  // with. The choices made inside a measurement (the unfused upconv's timer runs the
  // convolution's passes) are left out: an uninterrupted run that measured and a resumed one
  // that did not then record the same keys.
  std::map<std::string, std::string> Snapshot() const;
  // Pins each key's kernel: Choose returns it for that key without measuring (a run being
  // resumed). Throws std::invalid_argument naming an unknown kernel name.
  void Install(const std::map<std::string, std::string>& choices);
  // Forgets every choice, pin and the loaded cache (tests).
  void Clear();

  // Seconds spent measuring in this process (a measurement nested in another counted once),
  // and how many keys were measured.
  double tuning_seconds() const;
  int measured_keys() const;

  static KernelChoices& Global();

 private:
  void LoadCacheLocked();

  mutable std::mutex mutex_;
  std::map<std::string, ConvKernel> chosen_;    // key -> the kernel Choose returned
  std::map<std::string, ConvKernel> recorded_;  // the same, returned outside a measurement (Snapshot)
  std::map<std::string, ConvKernel> pinned_;    // key -> installed kernel
  std::map<std::string, ConvKernel> cache_;     // machine + '\t' + key -> cached kernel
  bool cache_loaded_ = false;
  double tuning_seconds_ = 0.0;
  int measured_keys_ = 0;
};

// Pins `pass` to `kernel` wherever that kernel applies (std::nullopt: no pin); tests.
void ForceConvKernel(ConvPass pass, std::optional<ConvKernel> kernel);
std::optional<ConvKernel> ForcedConvKernel(ConvPass pass);

// "<CPU model name> (family F, model M) | <build ISA> | <threads> threads | kernels vN",
// the cache's machine key.
std::string KernelMachineKey(int threads);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV_KERNEL_CHOICE_H_
