#ifndef ZDEPTH_SRC_NN_CONV_PRECISION_H_
#define ZDEPTH_SRC_NN_CONV_PRECISION_H_

// The operand precision of the float convolutions (issue 28, item 4; train --precision).
//   fp32 (default)  every kernel of conv2d.h in float;
//   bf16            the three passes of every convolution as im2col + GEMM on bfloat16
//                   operands with float accumulation (conv2d_bf16.h), the operands of
//                   PyTorch's CPU autocast: the weights, activations and gradients are rounded
//                   to bf16 as they enter the product (bf16.h), its sums are float (unlike
//                   autocast, the outputs stay float). Everything else stays float: the master weights, Adam's moments, the losses, the
//                   activations' storage, the bias, the upsampling.
// The gradient checks run double (conv2d_reference.h) or fp32, whatever this says.
//
// bf16 runs everywhere: on CPUs with AVX512_BF16 (AMD Zen 4 and 5, Intel Cooper Lake and
// Sapphire Rapids onwards) in VDPBF16PS, elsewhere in a portable loop that rounds the same
// way and is slower than fp32 (Bf16Native tells which).

#include <string>

namespace zdepth::nn {

enum class ConvPrecision { kFp32, kBf16 };

ConvPrecision ActiveConvPrecision();
// Each pass reads the precision as it routes: set it before a step, not while passes run.
void SetConvPrecision(ConvPrecision precision);
const char* ConvPrecisionName(ConvPrecision precision);  // "fp32", "bf16"
bool ParseConvPrecision(const std::string& name, ConvPrecision* precision);

// Whether the bf16 passes run on AVX512_BF16 here: the build has the instructions
// (-march=native on such a CPU) and the CPU executes them.
bool Bf16Native();

// Sets a precision for its lifetime and restores the one before (tests, a training run).
class ScopedConvPrecision {
 public:
  explicit ScopedConvPrecision(ConvPrecision precision) : previous_(ActiveConvPrecision()) {
    SetConvPrecision(precision);
  }
  ~ScopedConvPrecision() { SetConvPrecision(previous_); }
  ScopedConvPrecision(const ScopedConvPrecision&) = delete;
  ScopedConvPrecision& operator=(const ScopedConvPrecision&) = delete;

 private:
  ConvPrecision previous_;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV_PRECISION_H_
