// The bf16 convolution (src/nn/conv_precision.h, conv2d_bf16.h, bf16_gemm.h): the rounding of
// bf16.h on hand-derived values; the GEMM and every pass of the convolution against the double
// reference on operands that bf16 represents exactly, where they must agree to float
// accumulation; and the control that the same check catches a product of unrounded operands,
// so that the tests tell bf16 from fp32. Both the VDPBF16PS kernel (where the CPU has
// AVX512_BF16; elsewhere kNative is the portable loop) and the portable loop are checked.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <random>
#include <string>
#include <vector>

#include "src/common/uniform_values.h"
#include "src/nn/bf16.h"
#include "src/nn/bf16_gemm.h"
#include "src/nn/conv2d.h"
#include "src/nn/conv2d_bf16.h"
#include "src/nn/conv2d_reference.h"
#include "src/nn/conv_kernel_choice.h"
#include "src/nn/conv_precision.h"
#include "tests/scaled_error.h"

namespace zdepth::nn {
namespace {

// Float accumulation of up to a few thousand products of values in [-1, 1], against the
// array's largest entry; a bf16 rounding of the operands (relative error up to 2^-8 per
// operand, random in sign) moves the result by about 1e-3 of it.
constexpr double kFloatSums = 2e-5;
constexpr double kUnroundedAtLeast = 1e-4;

std::vector<double> Values(std::size_t n, std::mt19937* rng, double lo = -1.0, double hi = 1.0) {
  return UniformValues(n, lo, hi, rng);
}
// The same values as bf16 represents them (the operands the bf16 passes see unchanged).
std::vector<double> Representable(std::vector<double> v) {
  for (double& x : v) x = RoundToBf16(static_cast<float>(x));
  return v;
}
std::vector<double> Rounded(const std::vector<double>& v) { return Representable(v); }

const char* KernelName(Bf16Kernel k) { return k == Bf16Kernel::kNative ? "native" : "portable"; }

TEST(Bf16Rounding, HandDerivedValues) {
  EXPECT_EQ(RoundToBf16(1.0f), 1.0f);
  EXPECT_EQ(RoundToBf16(-2.5f), -2.5f);  // -1.01b x 2: 2 mantissa bits, representable
  // bf16 keeps 7 mantissa bits: near 1 its step is 2^-7.
  EXPECT_EQ(RoundToBf16(1.0f + std::ldexp(1.0f, -8)), 1.0f);  // halfway, to the even 1.0
  EXPECT_EQ(RoundToBf16(1.0f + 3 * std::ldexp(1.0f, -8)), 1.0f + std::ldexp(1.0f, -6));  // halfway, to even
  EXPECT_EQ(RoundToBf16(1.0f + std::ldexp(1.0f, -8) + std::ldexp(1.0f, -20)), 1.0f + std::ldexp(1.0f, -7));
  EXPECT_EQ(RoundToBf16(1.0f + std::ldexp(1.0f, -8) - std::ldexp(1.0f, -20)), 1.0f);
  // Denormals become a zero of their sign; the largest float rounds up to infinity.
  EXPECT_EQ(RoundToBf16(1e-40f), 0.0f);
  EXPECT_TRUE(std::signbit(RoundToBf16(-1e-40f)));
  EXPECT_EQ(RoundToBf16(std::numeric_limits<float>::max()), std::numeric_limits<float>::infinity());
  EXPECT_EQ(RoundToBf16(-std::numeric_limits<float>::infinity()), -std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(RoundToBf16(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(RoundToBf16(std::numeric_limits<float>::signaling_NaN())));
  // 1.0f = 0x3F800000, -2.0f = 0xC0000000: the top halves, the even element low.
  EXPECT_EQ(Bf16Pair(1.0f, -2.0f), 0xC0003F80u);
}

struct GemmCase {
  int m, n, k;
  bool a_transposed, b_transposed, accumulate;
};

// C = [C0 +] op(A) op(B) in double, op(A) (m, k), op(B) (k, n).
std::vector<double> ReferenceGemm(const GemmCase& c, const std::vector<double>& a, const std::vector<double>& b,
                                  const std::vector<double>& c0) {
  std::vector<double> out(static_cast<std::size_t>(c.m) * c.n);
  for (int i = 0; i < c.m; ++i)
    for (int j = 0; j < c.n; ++j) {
      double sum = c.accumulate ? c0[static_cast<std::size_t>(i) * c.n + j] : 0.0;
      for (int p = 0; p < c.k; ++p)
        sum += (c.a_transposed ? a[static_cast<std::size_t>(p) * c.m + i] : a[static_cast<std::size_t>(i) * c.k + p]) *
               (c.b_transposed ? b[static_cast<std::size_t>(j) * c.k + p] : b[static_cast<std::size_t>(p) * c.n + j]);
      out[static_cast<std::size_t>(i) * c.n + j] = sum;
    }
  return out;
}

std::vector<float> RunGemm(const GemmCase& c, const std::vector<double>& a, const std::vector<double>& b,
                           const std::vector<double>& c0, Bf16Kernel kernel) {
  const std::vector<float> af = ToFloat(a), bf = ToFloat(b);
  std::vector<float> out = ToFloat(c0);
  const GemmOperand ga{af.data(), c.a_transposed ? c.m : c.k, c.a_transposed};
  const GemmOperand gb{bf.data(), c.b_transposed ? c.k : c.n, c.b_transposed};
  Bf16Gemm(c.m, c.n, c.k, ga, Bf16BOperand::Matrix(gb), out.data(), c.n, c.accumulate, kernel);
  return out;
}

// Shapes past every block edge: odd k (a zero partner), k over one 256-block, n over one
// 1024-column block and not a whole 32-column panel, m not a whole 8-row tile nor 96-row block;
// both layouts of op(B) (kColumns with k a multiple of 16 takes the transposing pack).
const std::vector<GemmCase> kGemmCases = {
    {5, 7, 3, false, false, false},     {19, 45, 301, false, false, true}, {8, 1100, 64, true, false, false},
    {100, 33, 512, false, true, false}, {13, 70, 257, true, true, true},   {3, 1, 1, false, false, true},
};

TEST(Bf16Gemm, MatchesTheDoubleProductOfRepresentableOperands) {
  for (Bf16Kernel kernel : {Bf16Kernel::kNative, Bf16Kernel::kPortable})
    for (const GemmCase& c : kGemmCases) {
      SCOPED_TRACE(std::string(KernelName(kernel)) + " m " + std::to_string(c.m) + " n " + std::to_string(c.n) +
                   " k " + std::to_string(c.k) + (c.a_transposed ? " A^T" : "") + (c.b_transposed ? " B^T" : ""));
      std::mt19937 rng(17 + c.m + c.n + c.k);
      const auto a = Representable(Values(static_cast<std::size_t>(c.m) * c.k, &rng));
      const auto b = Representable(Values(static_cast<std::size_t>(c.k) * c.n, &rng));
      const auto c0 = Values(static_cast<std::size_t>(c.m) * c.n, &rng);
      EXPECT_LT(ScaledError(RunGemm(c, a, b, c0, kernel), ReferenceGemm(c, a, b, c0)), kFloatSums);
    }
}

// The control: on operands bf16 cannot represent, the result is the product of the rounded
// ones, and the check above would catch a GEMM that multiplied the unrounded ones.
TEST(Bf16Gemm, ControlUnroundedOperandsAreRoundedFirst) {
  for (Bf16Kernel kernel : {Bf16Kernel::kNative, Bf16Kernel::kPortable}) {
    SCOPED_TRACE(KernelName(kernel));
    const GemmCase c{19, 45, 301, false, true, false};
    std::mt19937 rng(3);
    const auto a = Values(static_cast<std::size_t>(c.m) * c.k, &rng);
    const auto b = Values(static_cast<std::size_t>(c.k) * c.n, &rng);
    const std::vector<double> c0(static_cast<std::size_t>(c.m) * c.n, 0.0);
    const std::vector<float> got = RunGemm(c, a, b, c0, kernel);
    EXPECT_LT(ScaledError(got, ReferenceGemm(c, Rounded(a), Rounded(b), c0)), kFloatSums);
    EXPECT_GT(ScaledError(got, ReferenceGemm(c, a, b, c0)), kUnroundedAtLeast);
  }
}

// The network's layer classes at small sizes: 3x3 stride 1 and 2, 5x5 and 7x7 (encoder),
// a 2-channel head, odd sizes, K odd, a batch of 2; identity activation, so that g = dout is
// representable too.
const std::vector<Conv2dShape> kConvShapes = {
    Conv2dShape::Make(2, 5, 9, 13, 7, 3, 1),  Conv2dShape::Make(2, 6, 10, 17, 9, 3, 2),
    Conv2dShape::Make(1, 3, 16, 20, 8, 7, 2), Conv2dShape::Make(2, 8, 12, 12, 16, 5, 1),
    Conv2dShape::Make(1, 16, 8, 40, 2, 3, 1), Conv2dShape::Make(1, 33, 4, 6, 40, 3, 1),
    Conv2dShape::Make(2, 4, 24, 32, 8, 3, 1),  // P = 1536: a second 1024-column block of the forward
};

struct ConvData {
  std::vector<double> in, weight, bias, dout, din0;
};
ConvData MakeConvData(const Conv2dShape& s, bool representable, unsigned seed) {
  std::mt19937 rng(seed);
  ConvData d{Values(s.in_count(), &rng), Values(s.weight_count(), &rng, -0.3, 0.3),
             Values(static_cast<std::size_t>(s.out_channels), &rng, -0.2, 0.2), Values(s.out_count(), &rng),
             Values(s.in_count(), &rng)};
  if (representable)
    for (auto* v : {&d.in, &d.weight, &d.dout}) *v = Representable(*v);
  return d;
}

struct ConvResult {
  std::vector<float> out, din, dweight, dbias;
};
// chunk: the dL/din product's columns per chunk (0: the 64 MB budget).
ConvResult RunBf16Conv(const Conv2dShape& s, const ConvData& d, Bf16Kernel kernel, int chunk = 0) {
  ConvResult r;
  const std::vector<float> in = ToFloat(d.in), w = ToFloat(d.weight), b = ToFloat(d.bias);
  ConvWorkspace ws;
  r.out.resize(s.out_count());
  Conv2dForwardBf16(s, in.data(), w.data(), b.data(), r.out.data(), &ws, kernel);
  std::vector<float> g = ToFloat(d.dout);
  r.din = ToFloat(d.din0);
  r.dweight.assign(s.weight_count(), 0.25f);
  r.dbias.assign(static_cast<std::size_t>(s.out_channels), -0.5f);
  if (chunk == 0) {
    Conv2dBackwardBf16(s, in.data(), w.data(), r.out.data(), g.data(), r.din.data(), true, r.dweight.data(),
                       r.dbias.data(), &ws, kernel);
  } else {  // identity activation: g is dL/dpre already
    Conv2dWeightGradientBf16(s, in.data(), g.data(), r.dweight.data(), &ws, kernel);
    for (int o = 0; o < s.out_channels; ++o)
      for (int n = 0; n < s.batch; ++n)
        for (int t = 0; t < s.out_height() * s.out_width(); ++t)
          r.dbias[o] += g[(static_cast<std::size_t>(n) * s.out_channels + o) * s.out_height() * s.out_width() + t];
    Conv2dInputGradientBf16(s, w.data(), g.data(), r.din.data(), true, &ws, kernel, chunk);
  }
  return r;
}

struct ReferenceResult {
  std::vector<double> out, din, dweight, dbias;
};
ReferenceResult RunReference(const Conv2dShape& s, const ConvData& d) {
  ReferenceResult r;
  r.out.resize(s.out_count());
  Conv2dForwardReference(s, d.in.data(), d.weight.data(), d.bias.data(), r.out.data());
  std::vector<double> g = d.dout;
  r.din = d.din0;
  r.dweight.assign(s.weight_count(), 0.25);
  r.dbias.assign(static_cast<std::size_t>(s.out_channels), -0.5);
  Conv2dBackwardReference(s, d.in.data(), d.weight.data(), r.out.data(), g.data(), r.din.data(), true,
                          r.dweight.data(), r.dbias.data());
  return r;
}

TEST(Conv2dBf16, EveryPassMatchesTheReferenceOnRepresentableOperands) {
  for (Bf16Kernel kernel : {Bf16Kernel::kNative, Bf16Kernel::kPortable})
    for (const Conv2dShape& s : kConvShapes) {
      SCOPED_TRACE(std::string(KernelName(kernel)) + " " + s.ToString());
      const ConvData d = MakeConvData(s, true, 7 + s.in_width);
      const ConvResult got = RunBf16Conv(s, d, kernel);
      const ReferenceResult want = RunReference(s, d);
      EXPECT_LT(ScaledError(got.out, want.out), kFloatSums);
      EXPECT_LT(ScaledError(got.dweight, want.dweight), kFloatSums);
      EXPECT_LT(ScaledError(got.dbias, want.dbias), kFloatSums);
      EXPECT_LT(ScaledError(got.din, want.din), kFloatSums);
    }
}

// dL/din in several products of columns, the last one short: the chunk offsets of the
// gradient rows and of col2im (the 64 MB budget makes one chunk of every shape above).
TEST(Conv2dBf16, TheInputGradientInChunksIsTheSame) {
  const Conv2dShape s = Conv2dShape::Make(2, 6, 10, 17, 9, 3, 2);  // P = 2 x 5 x 9 = 90
  for (int chunk : {7, 45, 89}) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    const ConvData d = MakeConvData(s, true, 23);
    const ConvResult got = RunBf16Conv(s, d, Bf16Kernel::kNative, chunk);
    const ReferenceResult want = RunReference(s, d);
    EXPECT_LT(ScaledError(got.din, want.din), kFloatSums);
    EXPECT_LT(ScaledError(got.dweight, want.dweight), kFloatSums);
  }
}

// An ELU epilogue: g = dout act'(out) is rounded as it enters the products, so the bound is
// bf16's, not float's (a wrong order of act' and the products would miss it by far).
TEST(Conv2dBf16, AnEluEpilogueAgreesToBf16Rounding) {
  const Conv2dShape s = Conv2dShape::Make(2, 8, 12, 12, 16, 3, 1, Activation::kElu);
  const ConvData d = MakeConvData(s, true, 29);
  const ConvResult got = RunBf16Conv(s, d, Bf16Kernel::kNative);
  const ReferenceResult want = RunReference(s, d);
  EXPECT_LT(ScaledError(got.out, want.out), kFloatSums);  // the forward's operands are representable
  EXPECT_LT(ScaledError(got.dbias, want.dbias), kFloatSums);
  EXPECT_LT(ScaledError(got.dweight, want.dweight), 1e-2);
  EXPECT_LT(ScaledError(got.din, want.din), 1e-2);
}

// The control: the same comparison on operands bf16 does not represent fails for the
// products (forward, dW, dL/din) by far more than float sums; the bias, summed in float from
// g, does not depend on the rounding and still agrees.
TEST(Conv2dBf16, ControlUnroundedOperandsFailTheSameCheck) {
  const Conv2dShape s = Conv2dShape::Make(2, 8, 12, 12, 16, 5, 1);
  const ConvData d = MakeConvData(s, false, 11);
  const ConvResult got = RunBf16Conv(s, d, Bf16Kernel::kNative);
  const ReferenceResult want = RunReference(s, d);
  EXPECT_GT(ScaledError(got.out, want.out), kUnroundedAtLeast);
  EXPECT_GT(ScaledError(got.dweight, want.dweight), kUnroundedAtLeast);
  EXPECT_GT(ScaledError(got.din, want.din), kUnroundedAtLeast);
  EXPECT_LT(ScaledError(got.dbias, want.dbias), kFloatSums);
  // Within bf16's own error of the exact result.
  EXPECT_LT(ScaledError(got.out, want.out), 2e-2);
  EXPECT_LT(ScaledError(got.dweight, want.dweight), 2e-2);
  EXPECT_LT(ScaledError(got.din, want.din), 2e-2);
}

// The production entry points take the bf16 passes under ConvPrecision::kBf16 (the same
// numbers as conv2d_bf16.h's functions, on a shape with an ELU epilogue), the fp32 kernels
// otherwise, and the upconvs are never fused under bf16.
TEST(Conv2dBf16, ThePrecisionRoutesTheProductionPasses) {
  const Conv2dShape s = Conv2dShape::Make(2, 32, 16, 32, 32, 3, 1, Activation::kElu);
  const ConvData d = MakeConvData(s, false, 5);
  const std::vector<float> in = ToFloat(d.in), w = ToFloat(d.weight), b = ToFloat(d.bias);
  ConvWorkspace ws;
  std::vector<float> direct(s.out_count()), routed(s.out_count()), fp32(s.out_count());
  Conv2dForwardBf16(s, in.data(), w.data(), b.data(), direct.data(), &ws);
  {
    const ScopedConvPrecision bf16(ConvPrecision::kBf16);
    EXPECT_EQ(ActiveConvPrecision(), ConvPrecision::kBf16);
    Conv2dForward<float>(s, in.data(), w.data(), b.data(), routed.data(), &ws);
  }
  EXPECT_EQ(ActiveConvPrecision(), ConvPrecision::kFp32);
  Conv2dForward<float>(s, in.data(), w.data(), b.data(), fp32.data(), &ws);
  EXPECT_EQ(routed, direct);
  // The backward too: the routed gradients are conv2d_bf16.h's.
  auto backward = [&](bool bf16) {
    std::vector<float> g = ToFloat(d.dout), din(s.in_count()), dw(s.weight_count(), 0.0f), db(s.out_channels, 0.0f);
    if (bf16) {
      const ScopedConvPrecision scoped(ConvPrecision::kBf16);
      Conv2dBackward<float>(s, in.data(), w.data(), direct.data(), g.data(), din.data(), false, dw.data(), db.data(), &ws);
    } else {
      Conv2dBackwardBf16(s, in.data(), w.data(), direct.data(), g.data(), din.data(), false, dw.data(), db.data(), &ws);
    }
    din.insert(din.end(), dw.begin(), dw.end());
    return din;
  };
  EXPECT_EQ(backward(true), backward(false));
  std::vector<double> want(s.out_count());
  Conv2dForwardReference(s, d.in.data(), d.weight.data(), d.bias.data(), want.data());
  EXPECT_LT(ScaledError(fp32, want), kFloatSums);
  EXPECT_GT(ScaledError(routed, want), kUnroundedAtLeast);
}

// An upconv the fp32 kernels fuse (forced here, where the build has the fused pass) is never
// fused under bf16, and a fused pass met under bf16 (a network shaped under fp32) throws
// rather than computing in fp32.
TEST(Conv2dBf16, UpconvsAreNotFusedAndAFusedPassRefusesBf16) {
  const Conv2dShape s = Conv2dShape::Make(1, 32, 64, 64, 32, 3, 1, Activation::kElu);
  ForceConvKernel(ConvPass::kUpsampledFused, ConvKernel::kFused);
  EXPECT_EQ(Conv2dUpsampledFused(s), Conv2dUpsampledAvailable(s));
  {
    const ScopedConvPrecision bf16(ConvPrecision::kBf16);
    EXPECT_FALSE(Conv2dUpsampledFused(s));
    std::vector<float> x(static_cast<std::size_t>(32) * 32 * 32, 0.5f), w(s.weight_count(), 0.1f), b(32, 0.0f);
    std::vector<float> out(s.out_count());
    ConvWorkspace ws;
    EXPECT_THROW(Conv2dUpsampledForward(s, x.data(), w.data(), b.data(), out.data(), &ws), std::logic_error);
  }
  ForceConvKernel(ConvPass::kUpsampledFused, std::nullopt);
}

// Bf16Native says what the build and the CPU have: the compiler's __AVX512BF16__ and the
// kernel's avx512_bf16 flag in /proc/cpuinfo (read independently of the CPUID query).
TEST(ConvPrecision, Bf16NativeIsTheBuildsAndTheCpusBf16) {
  std::ifstream cpuinfo("/proc/cpuinfo");
  const std::string text((std::istreambuf_iterator<char>(cpuinfo)), std::istreambuf_iterator<char>());
  const bool cpu = text.find(" avx512_bf16") != std::string::npos;
#if defined(__AVX512BF16__)
  const bool build = true;
#else
  const bool build = false;
#endif
  std::printf("bf16: build %s, CPU %s\n", build ? "AVX512_BF16" : "without", cpu ? "avx512_bf16" : "without");
  EXPECT_EQ(Bf16Native(), build && cpu);
}

TEST(ConvPrecision, NamesParseAndUnknownOnesAreRefused) {
  ConvPrecision p = ConvPrecision::kFp32;
  EXPECT_TRUE(ParseConvPrecision("bf16", &p));
  EXPECT_EQ(p, ConvPrecision::kBf16);
  EXPECT_STREQ(ConvPrecisionName(p), "bf16");
  EXPECT_TRUE(ParseConvPrecision("fp32", &p));
  EXPECT_EQ(p, ConvPrecision::kFp32);
  EXPECT_FALSE(ParseConvPrecision("fp16", &p));
  EXPECT_EQ(p, ConvPrecision::kFp32);
}

}  // namespace
}  // namespace zdepth::nn
