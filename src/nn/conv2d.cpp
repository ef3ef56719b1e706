#include "src/nn/conv2d.h"

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/nn/backward_fault.h"
#include "src/nn/conv2d_bf16.h"
#include "src/nn/conv2d_gemm.h"
#include "src/nn/conv_blocked.h"
#include "src/nn/conv2d_reference.h"
#include "src/nn/conv_kernel_choice.h"
#include "src/nn/conv_kernels.h"
#include "src/nn/conv_precision.h"
#include "src/nn/simd.h"
#include "src/nn/upsample.h"

namespace zdepth::nn {

void Conv2dShape::Validate() const {
  auto fail = [this](const std::string& what) {
    throw std::invalid_argument("conv2d " + ToString() + ": " + what);
  };
  if (batch < 1) fail("batch must be >= 1");
  if (in_channels < 1 || out_channels < 1) fail("channel counts must be >= 1");
  if (kernel < 1 || kernel > kernels::kMaxTapSide) fail("kernel must be in [1, 16]");
  if (stride != 1 && stride != 2) fail("stride must be 1 or 2");
  if (in_height < 1 || in_width < 1) fail("input must be at least 1 x 1");
  if (out_height() < 1 || out_width() < 1) fail("output would be empty");
  if (in_width > kernels::kMaxRowColumns) fail("rows longer than 8192 columns are not supported");
  if (activation == Activation::kSigmoid && !(activation_scale > 0.0)) fail("sigmoid scale must be > 0");
}

void Conv2dShape::ValidColumns(int kx, int* x0, int* x1) const {
  const int p = pad(), Wo = out_width();
  *x0 = std::min(Wo, std::max(0, (p - kx + stride - 1) / stride));
  // last = W - 1 + p - kx < 0: no column (integer division would round -1 / 2 up to 0).
  const int last = in_width - 1 + p - kx;
  *x1 = std::max(*x0, last < 0 ? 0 : std::min(Wo, last / stride + 1));
}

std::string Conv2dShape::ToString() const {
  return "[N " + std::to_string(batch) + ", " + std::to_string(in_channels) + "->" + std::to_string(out_channels) +
         ", " + std::to_string(in_width) + "x" + std::to_string(in_height) + ", k" + std::to_string(kernel) + " s" +
         std::to_string(stride) + "]";
}

namespace {

// AMD family 0x19 with AVX-512 is Zen 4, whose FMA units are 256 bits wide (Zen 3, the same
// family, has no AVX-512 and never asks).
[[maybe_unused]] bool SplitsWideFma() {
#if !(defined(__x86_64__) || defined(__i386__))
  return false;
#else
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (!__get_cpuid(0, &eax, &ebx, &ecx, &edx)) return false;
  const bool amd = ebx == 0x68747541u && edx == 0x69746e65u && ecx == 0x444d4163u;  // "AuthenticAMD"
  if (!amd || !__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return false;
  const unsigned base = (eax >> 8) & 0xFu, extended = (eax >> 20) & 0xFFu;
  return base + (base == 0xFu ? extended : 0u) == 0x19u;
#endif
}

ConvLayout DefaultConvLayout() {
  if (const char* env = std::getenv("ZDEPTH_CONV_LAYOUT"); env != nullptr && *env != '\0') {
    if (std::strcmp(env, "rows") == 0) return ConvLayout::kRows;
    if (std::strcmp(env, "blocked") == 0) return ConvLayout::kBlocked;
    throw std::invalid_argument(std::string("ZDEPTH_CONV_LAYOUT must be 'rows' or 'blocked', got '") + env + "'");
  }
#if !defined(ZDEPTH_SIMD_KERNELS)
  return ConvLayout::kRows;
#elif defined(__AVX512F__)
  return SplitsWideFma() ? ConvLayout::kBlocked : ConvLayout::kRows;
#else
  return ConvLayout::kBlocked;
#endif
}

std::atomic<int> g_conv_layout{-1};  // -1: not chosen yet
std::atomic<bool> g_conv_layout_set{false};  // SetConvLayout was called

}  // namespace

ConvLayout ActiveConvLayout() {
  int layout = g_conv_layout.load(std::memory_order_relaxed);
  if (layout < 0) {
    layout = static_cast<int>(DefaultConvLayout());
    g_conv_layout.store(layout, std::memory_order_relaxed);
  }
  return static_cast<ConvLayout>(layout);
}

void SetConvLayout(ConvLayout layout) {
  g_conv_layout.store(static_cast<int>(layout), std::memory_order_relaxed);
  g_conv_layout_set.store(true, std::memory_order_relaxed);
}

bool ConvLayoutIsExplicit() {
  if (g_conv_layout_set.load(std::memory_order_relaxed)) return true;
  const char* env = std::getenv("ZDEPTH_CONV_LAYOUT");
  return env != nullptr && *env != '\0';
}

const char* ConvLayoutName(ConvLayout layout) { return layout == ConvLayout::kRows ? "rows" : "blocked"; }

template <>
void Conv2dForward<double>(const Conv2dShape& s, const double* in, const double* weight, const double* bias,
                           double* out, ConvWorkspace*) {
  Conv2dForwardReference(s, in, weight, bias, out);
}

template <>
void Conv2dBackward<double>(const Conv2dShape& s, const double* in, const double* weight, const double* out,
                            double* dout, double* din, bool accumulate_din, double* dweight, double* dbias,
                            ConvWorkspace*) {
  Conv2dBackwardReference(s, in, weight, out, dout, din, accumulate_din, dweight, dbias);
  ApplyBackwardFault(BackwardFault::kConv, din, s.in_count());
  ApplyBackwardFault(BackwardFault::kConv, dweight, s.weight_count());
  ApplyBackwardFault(BackwardFault::kConv, dbias, static_cast<std::size_t>(s.out_channels));
}

#if !defined(ZDEPTH_SIMD_KERNELS)

namespace {

// The one kernel of this build, recorded as every build's choices are (KernelChoices::Snapshot).
void RecordPortablePass(const Conv2dShape& s, ConvPass pass) {
  KernelChoices::Global().Choose(s, pass, {ConvKernel::kGemm}, ConvKernel::kGemm, nullptr);
}

}  // namespace

// Without AVX2 + FMA: im2col + the portable GEMM (conv2d_gemm.h).
template <>
void Conv2dForward<float>(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                          ConvWorkspace* ws) {
  ConvWorkspace local;
  if (ActiveConvPrecision() == ConvPrecision::kBf16)
    return Conv2dForwardBf16(s, in, weight, bias, out, ws != nullptr ? ws : &local);
  RecordPortablePass(s, ConvPass::kForward);
  Conv2dForwardGemm(s, in, weight, bias, out, ws != nullptr ? ws : &local);
}

template <>
void Conv2dBackward<float>(const Conv2dShape& s, const float* in, const float* weight, const float* out, float* dout,
                           float* din, bool accumulate_din, float* dweight, float* dbias, ConvWorkspace* ws) {
  ConvWorkspace local;
  if (ActiveConvPrecision() == ConvPrecision::kBf16)
    return Conv2dBackwardBf16(s, in, weight, out, dout, din, accumulate_din, dweight, dbias,
                              ws != nullptr ? ws : &local);
  RecordPortablePass(s, ConvPass::kWeightGradient);
  if (din != nullptr) RecordPortablePass(s, ConvPass::kInputGradient);
  Conv2dBackwardGemm(s, in, weight, out, dout, din, accumulate_din, dweight, dbias, ws != nullptr ? ws : &local);
}

std::vector<ConvKernel> ConvKernelCandidates(const Conv2dShape&, ConvPass pass) {
  if (pass == ConvPass::kUpsampledFused) return {ConvKernel::kUnfused};
  return {ConvKernel::kGemm};
}

bool Conv2dUpsampledAvailable(const Conv2dShape&) { return false; }
bool Conv2dUpsampledFused(const Conv2dShape&) { return false; }
void Conv2dUpsampledForward(const Conv2dShape&, const float*, const float*, const float*, float*, ConvWorkspace*) {
  throw std::logic_error("Conv2dUpsampledForward: no fused pass in this build");
}
void Conv2dUpsampledBackward(const Conv2dShape&, const float*, const float*, const float*, float*, float*, bool,
                             float*, float*, ConvWorkspace*) {
  throw std::logic_error("Conv2dUpsampledBackward: no fused pass in this build");
}

#else  // ZDEPTH_SIMD_KERNELS

namespace {

using kernels::RowSource;
using kernels::RowTarget;
using kernels::TapGrid;

// ---- Kernel routing: which implementation runs a float pass ------------------------------
//
// Each pass asks KernelFor (below) for its kernel: under the default policy the fastest of
// ConvKernelCandidates, measured once per shape and pass (conv_kernel_choice.h); under the
// `rules` policy (ZDEPTH_CONV_KERNELS=rules, or an explicit layout) RuleKernel, the table
// below, in the layout (ConvLayout, conv2d.h; ActiveConvLayout above): the last SetConvLayout
// (tests, benchmarks), else ZDEPTH_CONV_LAYOUT=rows|blocked, else DefaultConvLayout (kBlocked
// on AVX2 builds and on AVX-512 CPUs that split a 512-bit FMA, Zen 4; kRows on the other
// AVX-512 CPUs), the last two looked up once, by the first pass. Builds without
// ZDEPTH_SIMD_KERNELS do not route: every float pass there is im2col + the portable GEMM
// (Conv2dForwardGemm / Conv2dBackwardGemm), whatever the layout; double runs the reference
// loops (conv2d_reference.h) in every build.
//
// The rules, RuleKernel below: the first row that applies wins (Wo = s.out_width(), Ci / Co
// = input / output channels, "odd k" = BlockedConvAvailable; the kBlocked rows are skipped in
// kRows; '.': the row does not apply to that pass):
//
//   layout    condition                              forward     dW          dL/din
//   kBlocked  odd k, Ci >= 32, Co >= 16, Wo >= 16    kBlocked    kBlocked    kBlocked
//   kBlocked  odd k, Co >= 16, Wo > 128              kBlocked    .           .
//   kBlocked  Co >= 16, 32 <= Wo <= 64               kGemm       kGemm       kGemm
//   kBlocked  Co >= 16, 64 < Wo <= 128               .           kGemm       kGemm
//   both      Wo >= 64                               kRowsDirect kRowsDirect kRowsDirect
//   both      Wo >= 32, Co < 16                      .           kRowsDirect .
//   both      otherwise                              kRowsIm2col kRowsIm2col kRowsIm2col
//
// Within a kernel the shape alone decides the variant:
// - kBlocked (conv_blocked.h): Winograd where BlockedConvUsesWinograd (3x3, 5x5, 7x7 stride 1,
//   even sizes, >= 32 channels on both sides, enough 2 x 2 tiles; the dW from more tiles),
//   direct blocked convolution otherwise; the stride-2 dL/din by parity phases
//   (BlockedConvInputGradientStride2); dW and dL/din in one call (BlockedConvBackward, g
//   blocked once) where both are kBlocked at stride 1;
// - kGemm: im2col + GEMM (conv2d_gemm.h);
// - kRowsDirect: the row kernels (conv_kernels.h) on the tensor rows in place (even / odd
//   column planes for the stride-2 forward and dW; the stride-2 dL/din per input parity);
// - kRowsIm2col: the same row kernels on an im2col matrix, all images' pixels side by side.
// The decoder's fusion of the upsampling into its conv (Conv2dUpsampledFused) is decided per
// layer, before any pass: measured against upsampling then convolving, or by the rule
// FuseUpsampling below.
//
// Why (each rule measured per pass and layer of the network at 512 x 256, batch 4, with
// layer_passes_benchmark; the figures per CPU are in docs/performance.md and results/benchmarks/):
// - the channel-blocked layout for the forward, dW and dL/din (stride 1 or 2) of layers with
//   >= 32 input and >= 16 output channels (the 8-channel blocks full or nearly so) and rows of
//   >= 16 columns; the forward also for fewer input channels on rows of > 128 columns (enc1a:
//   3, iconv1: 18), the kernel skipping the last block's zero channels (their dW and dL/din
//   measured no faster blocked);
// - im2col + GEMM for dW of the mid-sized layers (32 to 128 output columns, >= 16 output
//   channels), whose rows are too short for the row kernels' 16-register tiles and border
//   masks, and for their other passes where the blocked layout does not apply (the forward up
//   to 64 columns);
// - the row kernels for the rest: the backward of the first layer (3 input channels) and
//   iconv1 (18), the 2-channel heads and the 4- and 8-column scales. Wide layers read the
//   tensor rows in place; below two 16-lane vectors per row (64 columns) the rows are gathered
//   into an im2col matrix. The dW reads the rows in place (16-lane dot products along the rows)
//   for rows of >= 4 chunks, or >= 2 with few output channels (heads), where the im2col copy
//   would cost more than the product; narrower layers use the row kernels' im2col product
//   (WeightGradientIm2col; measured on the DepthNet shapes).
ConvKernel RuleKernel(const Conv2dShape& s, ConvPass pass, ConvLayout layout) {
  const int wo = s.out_width(), ci = s.in_channels, co = s.out_channels;
  const bool forward = pass == ConvPass::kForward;
  if (layout == ConvLayout::kBlocked) {
    const bool blockable = BlockedConvAvailable(s) && co >= 16;
    if (blockable && ci >= 32 && wo >= 16) return ConvKernel::kBlocked;
    if (blockable && wo > 128 && forward) return ConvKernel::kBlocked;
    if (co >= 16 && wo >= 32 && wo <= 64) return ConvKernel::kGemm;
    if (co >= 16 && wo > 64 && wo <= 128 && !forward) return ConvKernel::kGemm;
  }
  if (wo >= 64) return ConvKernel::kRowsDirect;
  if (wo >= 32 && co < 16 && pass == ConvPass::kWeightGradient) return ConvKernel::kRowsDirect;
  return ConvKernel::kRowsIm2col;
}

// Whether UpConv runs s (the conv of the upsampled input) as the fused pass of conv_blocked.h:
// in the blocked layout only (kRows keeps upsample + conv), for inputs x of >= 32 columns
// (s.in_width >= 64: upconv1..4 at 512 x 256), measured per layer with layer_passes_benchmark
// at batch 1 and 4: there the three passes take 0.5 to 0.8 of upsample + conv (Winograd for
// >= 32 channels); for x of 16 columns and fewer (upconv5..7, 256 to 512 channels) summing the
// 4 parities' 2 x 2 weights costs more than the multiplies it saves.
bool FuseUpsampling(const Conv2dShape& s, ConvLayout layout) {
  return layout == ConvLayout::kBlocked && BlockedUpsampledConvAvailable(s) && s.in_width >= 64;
}

double TimePass(const Conv2dShape& s, ConvPass pass, ConvKernel kernel);

// The rules' blocked kernel split as the blocked passes split themselves (BlockedAlgorithm::
// kAuto): Winograd where its bounds say so, the direct kernels elsewhere.
ConvKernel BlockedRuleKernel(const Conv2dShape& s, ConvPass pass) {
  const bool winograd = pass == ConvPass::kForward          ? BlockedConvUsesWinograd(s, false)
                        : pass == ConvPass::kWeightGradient ? BlockedConvWeightGradientUsesWinograd(s)
                                                            : s.stride == 1 && BlockedConvUsesWinograd(s, true);
  return winograd ? ConvKernel::kWinograd : ConvKernel::kBlocked;
}

// The kernel of a pass (the routing's one entry point; conv_kernel_choice.h).
ConvKernel KernelFor(const Conv2dShape& s, ConvPass pass) {
  const ConvLayout layout = ActiveConvLayout();
  ConvKernel rule = pass == ConvPass::kUpsampledFused
                        ? (FuseUpsampling(s, layout) ? ConvKernel::kFused : ConvKernel::kUnfused)
                        : RuleKernel(s, pass, layout);
  if (rule == ConvKernel::kBlocked) rule = BlockedRuleKernel(s, pass);
  return KernelChoices::Global().Choose(s, pass, ConvKernelCandidates(s, pass), rule, TimePass);
}

// The blocked kernels' algorithm, and whether a kernel is one of the 16-lane ones.
BlockedAlgorithm AlgorithmOf(ConvKernel kernel) {
  return kernel == ConvKernel::kWinograd || kernel == ConvKernel::kWinograd16 ? BlockedAlgorithm::kWinograd
                                                                              : BlockedAlgorithm::kDirect;
}
bool IsBlocked8(ConvKernel k) { return k == ConvKernel::kBlocked || k == ConvKernel::kWinograd; }
bool IsBlocked16(ConvKernel k) { return k == ConvKernel::kBlocked16 || k == ConvKernel::kWinograd16; }

// Even columns first, then odd ones, per row: a stride-2 tap then reads consecutive floats.
int EvenColumns(int width) { return (width + 1) / 2; }

void DeinterleaveColumns(const float* in, int planes, int height, int width, float* out) {
  const int even = EvenColumns(width);
  const std::int64_t rows = static_cast<std::int64_t>(planes) * height;
#pragma omp parallel for schedule(static) if (rows * width > 32768)
  for (std::int64_t r = 0; r < rows; ++r) {
    const float* src = in + r * width;
    float* dst = out + r * width;
    for (int x = 0; x < even; ++x) dst[x] = src[2 * x];
    for (int x = 0; x < width / 2; ++x) dst[even + x] = src[2 * x + 1];
  }
}

// Forward taps: source row stride * y + ky - p, column stride * x + kx - p.
TapGrid ForwardTaps(const Conv2dShape& s) {
  TapGrid taps;
  taps.ty = taps.tx = s.kernel;
  taps.ystep = s.stride;
  const int p = s.pad(), even = EvenColumns(s.in_width);
  for (int k = 0; k < s.kernel; ++k) {
    taps.dy[k] = k - p;
    const int d = k - p;
    if (s.stride == 1) {
      taps.dx[k] = d;
      taps.plane_offset[k] = 0;
      taps.cols[k] = s.in_width;
    } else {
      const int odd = d & 1;  // column 2x + d lies in the odd plane iff d is odd
      taps.dx[k] = (d - odd) / 2;
      taps.plane_offset[k] = odd ? even : 0;
      taps.cols[k] = odd ? s.in_width / 2 : even;
    }
  }
  return taps;
}

// An NCHW tensor of `images` images as kernel rows.
RowSource ImageRows(const float* data, int channels, int height, int width, int images = 1) {
  RowSource src;
  src.data = data;
  src.channel_stride = static_cast<std::ptrdiff_t>(height) * width;
  src.row_stride = width;
  src.channels = channels;
  src.rows = height;
  src.image_stride = src.channel_stride * channels;
  src.images = images;
  return src;
}

RowTarget ImageTarget(float* data, int channels, int height, int width) {
  RowTarget t;
  t.data = data;
  t.channel_stride = static_cast<std::ptrdiff_t>(height) * width;
  t.row_stride = width;
  t.channels = channels;
  t.rows = height;
  t.cols = width;
  t.image_stride = t.channel_stride * channels;
  return t;
}

// The rows the forward taps read: the input itself (stride 1) or its columns split into
// even and odd planes in ws->staging (stride 2), all images.
RowSource InputRows(const Conv2dShape& s, const float* in, ConvWorkspace* ws) {
  const int Ci = s.in_channels, H = s.in_height, W = s.in_width;
  if (s.stride == 2) {
    ws->staging.Resize(s.in_count());
    DeinterleaveColumns(in, s.batch * Ci, H, W, ws->staging.data());
    in = ws->staging.data();
  }
  return ImageRows(in, Ci, H, W, s.batch);
}

// A matrix (channels x cols) seen as one row per channel, with a single centred tap.
TapGrid SingleTap(int cols) {
  TapGrid taps;
  taps.cols[0] = cols;
  return taps;
}

inline void ValidColumns(const Conv2dShape& s, int kx, int* x0, int* x1) { s.ValidColumns(kx, x0, x1); }

// columns (K x P), K = Ci k k, P = N Ho Wo: columns[(i k + ky) k + kx][(n Ho + y) Wo + x].
void Im2Col(const Conv2dShape& s, const float* in, float* columns) {
  const int k = s.kernel, p = s.pad(), Ho = s.out_height(), Wo = s.out_width(), W = s.in_width;
  const int K = s.in_channels * k * k;
  const std::size_t P = static_cast<std::size_t>(s.batch) * Ho * Wo;
#pragma omp parallel for schedule(static)
  for (int row = 0; row < K; ++row) {
    const int i = row / (k * k), ky = (row / k) % k, kx = row % k;
    int x0, x1;
    ValidColumns(s, kx, &x0, &x1);
    float* dst = columns + row * P;
    for (int n = 0; n < s.batch; ++n) {
      const float* plane = in + (static_cast<std::size_t>(n) * s.in_channels + i) * s.in_height * W;
      for (int y = 0; y < Ho; ++y, dst += Wo) {
        const int iy = s.stride * y + ky - p;
        if (iy < 0 || iy >= s.in_height) {
          std::fill(dst, dst + Wo, 0.0f);
          continue;
        }
        const float* src = plane + iy * W + kx - p;
        std::fill(dst, dst + x0, 0.0f);
        for (int x = x0; x < x1; ++x) dst[x] = src[s.stride * x];
        std::fill(dst + x1, dst + Wo, 0.0f);
      }
    }
  }
}

// The transpose, columns_t (P x K): the reduction over pixels of dW reads it row by row.
void Im2ColTransposed(const Conv2dShape& s, const float* in, float* columns_t) {
  const int k = s.kernel, p = s.pad(), Ho = s.out_height(), Wo = s.out_width(), W = s.in_width;
  const int K = s.in_channels * k * k;
  const std::int64_t P = static_cast<std::int64_t>(s.batch) * Ho * Wo;
#pragma omp parallel for schedule(static)
  for (std::int64_t q = 0; q < P; ++q) {
    const int n = static_cast<int>(q / (Ho * Wo)), y = static_cast<int>((q / Wo) % Ho), x = static_cast<int>(q % Wo);
    // Taps kx inside the row: 0 <= stride x + kx - p < W.
    const int kx0 = std::max(0, p - s.stride * x), kx1 = std::min(k, W + p - s.stride * x);
    float* dst = columns_t + q * K;
    const float* image = in + static_cast<std::size_t>(n) * s.in_channels * s.in_height * W;
    for (int i = 0; i < s.in_channels; ++i) {
      const float* plane = image + static_cast<std::size_t>(i) * s.in_height * W;
      for (int ky = 0; ky < k; ++ky, dst += k) {
        const int iy = s.stride * y + ky - p;
        if (iy < 0 || iy >= s.in_height) {
          std::fill(dst, dst + k, 0.0f);
          continue;
        }
        const float* src = plane + iy * W + s.stride * x - p;
        for (int kx = 0; kx < kx0; ++kx) dst[kx] = 0.0f;
        for (int kx = kx0; kx < kx1; ++kx) dst[kx] = src[kx];
        for (int kx = kx1; kx < k; ++kx) dst[kx] = 0.0f;
      }
    }
  }
}

// din (+)= col2im(dcolumns); parallel over input channels, each owned by one thread.
void Col2Im(const Conv2dShape& s, const float* dcolumns, float* din, bool accumulate) {
  const int k = s.kernel, p = s.pad(), Ho = s.out_height(), Wo = s.out_width();
  const std::size_t P = static_cast<std::size_t>(s.batch) * Ho * Wo;
  const std::size_t plane_size = static_cast<std::size_t>(s.in_height) * s.in_width;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < s.in_channels; ++i) {
    for (int n = 0; n < s.batch; ++n) {
      float* plane = din + (static_cast<std::size_t>(n) * s.in_channels + i) * plane_size;
      if (!accumulate) std::fill(plane, plane + plane_size, 0.0f);
      for (int ky = 0; ky < k; ++ky)
        for (int kx = 0; kx < k; ++kx) {
          const float* src = dcolumns + ((static_cast<std::size_t>(i) * k + ky) * k + kx) * P +
                             static_cast<std::size_t>(n) * Ho * Wo;
          for (int y = 0; y < Ho; ++y) {
            const int iy = s.stride * y + ky - p;
            if (iy < 0 || iy >= s.in_height) continue;
            for (int x = 0; x < Wo; ++x) {
              const int ix = s.stride * x + kx - p;
              if (ix >= 0 && ix < s.in_width) plane[iy * s.in_width + ix] += src[y * Wo + x];
            }
          }
        }
    }
  }
}

// (N, C, HW) <-> (C, N HW): the im2col path keeps all images' pixels of a channel in one row.
void BatchToRows(const float* in, int batch, int channels, std::size_t plane, float* rows) {
#pragma omp parallel for schedule(static) if (static_cast<std::size_t>(batch) * channels * plane > 32768)
  for (int c = 0; c < channels; ++c)
    for (int n = 0; n < batch; ++n)
      std::memcpy(rows + (static_cast<std::size_t>(c) * batch + n) * plane,
                  in + (static_cast<std::size_t>(n) * channels + c) * plane, plane * sizeof(float));
}
void RowsToBatch(const float* rows, int batch, int channels, std::size_t plane, float* out) {
#pragma omp parallel for schedule(static) if (static_cast<std::size_t>(batch) * channels * plane > 32768)
  for (int c = 0; c < channels; ++c)
    for (int n = 0; n < batch; ++n)
      std::memcpy(out + (static_cast<std::size_t>(n) * channels + c) * plane,
                  rows + (static_cast<std::size_t>(c) * batch + n) * plane, plane * sizeof(float));
}

// The sum of n floats, 4 vector accumulators then their lanes (a fixed order).
float SumFloats(const float* p, std::size_t n) {
  using namespace simd;
  constexpr std::size_t L = kLanes;
  Vec a0 = Zero(), a1 = Zero(), a2 = Zero(), a3 = Zero();
  std::size_t i = 0;
  for (; i + 4 * L <= n; i += 4 * L) {
    a0 = Add(a0, Load(p + i));
    a1 = Add(a1, Load(p + i + L));
    a2 = Add(a2, Load(p + i + 2 * L));
    a3 = Add(a3, Load(p + i + 3 * L));
  }
  for (; i + L <= n; i += L) a0 = Add(a0, Load(p + i));
  float sum = ReduceAdd(Add(Add(a0, a1), Add(a2, a3)));
  for (; i < n; ++i) sum += p[i];
  return sum;
}

// dout = act'(out) dout (dL/dpre), and dbias += its per-channel sums, in one pass over the
// output: each chunk is summed while it is still in L1.
void ActivationAndBiasBackward(const Conv2dShape& s, const float* out, float* dout, float* dbias) {
  const std::size_t plane = static_cast<std::size_t>(s.out_height()) * s.out_width();
  constexpr std::size_t kChunk = 2048;
#pragma omp parallel for schedule(static) if (s.out_count() > 32768)
  for (int o = 0; o < s.out_channels; ++o) {
    double sum = 0.0;
    for (int n = 0; n < s.batch; ++n) {
      const std::size_t at = (static_cast<std::size_t>(n) * s.out_channels + o) * plane;
      for (std::size_t b = 0; b < plane; b += kChunk) {
        const std::size_t len = std::min(kChunk, plane - b);
        if (s.activation != Activation::kIdentity)
          ActivationBackward<float>(s.activation, out + at + b, dout + at + b, dout + at + b, len,
                                    static_cast<float>(s.activation_scale));
        sum += SumFloats(dout + at + b, len);
      }
    }
    dbias[o] += static_cast<float>(sum);
  }
}

// dL/din for stride 2, split by the parity (ry, rx) of the input pixel: din(2a + ry, 2b + rx)
// = sum over ky = ry + p (mod 2), kx = rx + p (mod 2) of W(o, i, ky, kx)
//   g(o, a + (ry + p - ky) / 2, b + (rx + p - kx) / 2), a stride-1 row convolution of g.
struct Phase {
  TapGrid taps;
  int ky[kernels::kMaxTapSide], kx[kernels::kMaxTapSide];
  int rows, cols;
};

Phase MakePhase(const Conv2dShape& s, int ry, int rx) {
  Phase ph;
  const int p = s.pad(), Ho = s.out_height(), Wo = s.out_width();
  ph.taps.ty = ph.taps.tx = 0;
  for (int k = s.kernel - 1; k >= 0; --k) {  // descending k: dy ascending
    if (((ry + p - k) & 1) == 0) {
      ph.ky[ph.taps.ty] = k;
      ph.taps.dy[ph.taps.ty++] = (ry + p - k) / 2;
    }
    if (((rx + p - k) & 1) == 0) {
      ph.kx[ph.taps.tx] = k;
      ph.taps.dx[ph.taps.tx] = (rx + p - k) / 2;
      ph.taps.cols[ph.taps.tx++] = Wo;
    }
  }
  (void)Ho;
  ph.rows = (s.in_height - ry + 1) / 2;
  ph.cols = (s.in_width - rx + 1) / 2;
  return ph;
}

void ForwardWith(ConvKernel kernel, const Conv2dShape& s, const float* in, const float* weight, const float* bias,
                 float* out, ConvWorkspace* ws) {
  const int Ci = s.in_channels, Co = s.out_channels, T = s.kernel * s.kernel;
  const int Ho = s.out_height(), Wo = s.out_width();
  const float scale = static_cast<float>(s.activation_scale);
  if (IsBlocked8(kernel)) {
    BlockedConvForward(s, in, weight, bias, out, ws, 0, AlgorithmOf(kernel));
    return;
  }
  if (IsBlocked16(kernel)) {
    lanes16::BlockedConvForward(s, in, weight, bias, out, ws, 0, AlgorithmOf(kernel));
    return;
  }
  if (kernel == ConvKernel::kGemm) {
    Conv2dForwardGemm(s, in, weight, bias, out, ws);
    return;
  }
  if (kernel == ConvKernel::kRowsDirect) {
    const kernels::TileShape tile = kernels::ChooseTile(Co, Wo);
    const TapGrid taps = ForwardTaps(s);
    kernels::RowConvolution(InputRows(s, in, ws), taps, kernels::AOperand::Strided(weight, Ci * T, 1), tile, bias,
                            s.activation, scale, false, ImageTarget(out, Co, Ho, Wo));
    return;
  }
  // ConvKernel::kRowsIm2col
  const int K = Ci * T;
  const int P = s.batch * Ho * Wo;
  const kernels::TileShape tile = kernels::ChooseTile(Co, P);
  ws->columns.Resize(static_cast<std::size_t>(K) * P);
  ws->staging.Resize(static_cast<std::size_t>(Co) * P);
  Im2Col(s, in, ws->columns.data());
  kernels::RowConvolution(ImageRows(ws->columns.data(), K, 1, P), SingleTap(P), kernels::AOperand::Strided(weight, K, 1),
                          tile, bias, s.activation, scale, false, ImageTarget(ws->staging.data(), Co, 1, P));
  RowsToBatch(ws->staging.data(), s.batch, Co, static_cast<std::size_t>(Ho) * Wo, out);
}

// dW from rows read in place (16-lane dot products along the rows; kRowsDirect).
void WeightGradientDirect(const Conv2dShape& s, const float* in, const float* g, float* dweight, ConvWorkspace* ws) {
  kernels::RowWeightGradient(InputRows(s, in, ws), ForwardTaps(s), g, s.out_channels, s.out_height(), s.out_width(),
                             dweight);
}

// dW (Co x K) += g (Co x P) columns_t (P x K), all images' pixels in one reduction.
void WeightGradientIm2col(const Conv2dShape& s, const float* in, const float* g_rows, float* dweight,
                          ConvWorkspace* ws) {
  const int Co = s.out_channels, K = s.in_channels * s.kernel * s.kernel;
  const int P = s.batch * s.out_height() * s.out_width();
  ws->columns.Resize(static_cast<std::size_t>(K) * P);
  Im2ColTransposed(s, in, ws->columns.data());
  const kernels::TileShape tile = kernels::ChooseTile(Co, K);
  // Packed, although g is row-major already: its rows are P apart and read MR at a time.
  ws->packed.Resize(kernels::PackedSize(Co, P, 1, tile.mr));
  kernels::PackA(Co, P, 1, tile.mr, [&](int m, int c, int) { return g_rows[static_cast<std::size_t>(m) * P + c]; },
                 ws->packed.data());
  kernels::RowConvolution(ImageRows(ws->columns.data(), P, 1, K), SingleTap(K), kernels::AOperand::Packed(ws->packed.data()),
                          tile, nullptr, Activation::kIdentity, 1.0f, true, ImageTarget(dweight, Co, 1, K));
}

// din = row convolution of g with W transposed (o <-> i) and the taps mirrored (stride 1).
void InputGradientStride1(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                          ConvWorkspace* ws) {
  const int Ci = s.in_channels, Co = s.out_channels, T = s.kernel * s.kernel, k = s.kernel, p = s.pad();
  const int H = s.in_height, W = s.in_width, Ho = s.out_height(), Wo = s.out_width();
  TapGrid back;
  back.ty = back.tx = k;
  for (int t = 0; t < k; ++t) {
    back.dy[t] = p - t;
    back.dx[t] = p - t;
    back.cols[t] = Wo;
  }
  const kernels::TileShape tile = kernels::ChooseTile(Ci, W);
  ws->packed.Resize(kernels::PackedSize(Ci, Co, T, tile.mr));
  kernels::PackA(Ci, Co, T, tile.mr,
                 [&](int m, int c, int t) { return weight[(static_cast<std::size_t>(c) * Ci + m) * T + t]; },
                 ws->packed.data());
  kernels::RowConvolution(ImageRows(g, Co, Ho, Wo, s.batch), back, kernels::AOperand::Packed(ws->packed.data()), tile,
                          nullptr, Activation::kIdentity, 1.0f, accumulate, ImageTarget(din, Ci, H, W));
}

void InputGradientStride2(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                          ConvWorkspace* ws) {
  const int Ci = s.in_channels, Co = s.out_channels, k = s.kernel;
  const int H = s.in_height, W = s.in_width, Ho = s.out_height(), Wo = s.out_width();
  Phase phases[4];
  kernels::TileShape tiles[4];
  std::size_t offsets[5] = {0};
  for (int r = 0; r < 4; ++r) {
    phases[r] = MakePhase(s, r / 2, r % 2);
    tiles[r] = kernels::ChooseTile(Ci, phases[r].cols);
    offsets[r + 1] = offsets[r] + kernels::PackedSize(Ci, Co, phases[r].taps.taps(), tiles[r].mr);
  }
  ws->packed.Resize(offsets[4]);
  for (int r = 0; r < 4; ++r) {
    const Phase& ph = phases[r];
    if (ph.taps.taps() == 0) continue;
    kernels::PackA(Ci, Co, ph.taps.taps(), tiles[r].mr,
                   [&](int m, int c, int t) {
                     const int ky = ph.ky[t / ph.taps.tx], kx = ph.kx[t % ph.taps.tx];
                     return weight[((static_cast<std::size_t>(c) * Ci + m) * k + ky) * k + kx];
                   },
                   ws->packed.data() + offsets[r]);
  }
  ws->gradient.Resize(static_cast<std::size_t>(s.batch) * Ci * phases[0].rows * phases[0].cols);
  float* buffer = ws->gradient.data();
  for (int r = 0; r < 4; ++r) {
    const Phase& ph = phases[r];
    const int ry = r / 2, rx = r % 2;
    if (ph.rows == 0 || ph.cols == 0) continue;
    const std::size_t phase_plane = static_cast<std::size_t>(ph.rows) * ph.cols;
    if (ph.taps.taps() == 0) {
      std::fill(buffer, buffer + s.batch * Ci * phase_plane, 0.0f);
    } else {
      kernels::RowConvolution(ImageRows(g, Co, Ho, Wo, s.batch), ph.taps,
                              kernels::AOperand::Packed(ws->packed.data() + offsets[r]), tiles[r], nullptr,
                              Activation::kIdentity, 1.0f, false, ImageTarget(buffer, Ci, ph.rows, ph.cols));
    }
    const int planes = s.batch * Ci;
#pragma omp parallel for schedule(static)
    for (int plane = 0; plane < planes; ++plane)
      for (int a = 0; a < ph.rows; ++a) {
        const float* src = buffer + plane * phase_plane + static_cast<std::size_t>(a) * ph.cols;
        float* dst = din + (static_cast<std::size_t>(plane) * H + 2 * a + ry) * W + rx;
        if (accumulate) {
          for (int b = 0; b < ph.cols; ++b) dst[2 * b] += src[b];
        } else {
          for (int b = 0; b < ph.cols; ++b) dst[2 * b] = src[b];
        }
      }
  }
}

// dcolumns (K x P) = W^T g, then col2im.
void InputGradientIm2col(const Conv2dShape& s, const float* weight, const float* g_rows, float* din, bool accumulate,
                         ConvWorkspace* ws) {
  const int Co = s.out_channels, K = s.in_channels * s.kernel * s.kernel;
  const int P = s.batch * s.out_height() * s.out_width();
  const kernels::TileShape tile = kernels::ChooseTile(K, P);
  ws->columns.Resize(static_cast<std::size_t>(K) * P);
  // A(m = k, c = o) = W(o, k): the weights read in place, column-major.
  kernels::RowConvolution(ImageRows(g_rows, Co, 1, P), SingleTap(P), kernels::AOperand::Strided(weight, 1, K), tile,
                          nullptr, Activation::kIdentity, 1.0f, false, ImageTarget(ws->columns.data(), K, 1, P));
  Col2Im(s, ws->columns.data(), din, accumulate);
}

// g_rows: g as (Co, N Ho Wo) rows (BatchToRows), read by kRowsIm2col only.
void WeightGradientWith(ConvKernel kernel, const Conv2dShape& s, const float* in, const float* g, const float* g_rows,
                        float* dweight, ConvWorkspace* ws) {
  if (IsBlocked8(kernel)) {
    BlockedConvWeightGradient(s, in, g, dweight, ws, AlgorithmOf(kernel));
  } else if (IsBlocked16(kernel)) {
    lanes16::BlockedConvWeightGradient(s, in, g, dweight, ws, AlgorithmOf(kernel));
  } else if (kernel == ConvKernel::kGemm) {
    Conv2dWeightGradientGemm(s, in, g, dweight, nullptr, ws);
  } else if (kernel == ConvKernel::kRowsDirect) {
    WeightGradientDirect(s, in, g, dweight, ws);
  } else {  // ConvKernel::kRowsIm2col
    WeightGradientIm2col(s, in, g_rows, dweight, ws);
  }
}

void InputGradientWith(ConvKernel kernel, const Conv2dShape& s, const float* weight, const float* g,
                       const float* g_rows, float* din, bool accumulate, ConvWorkspace* ws) {
  if (IsBlocked8(kernel) && s.stride == 1) {
    BlockedConvInputGradient(s, weight, g, din, accumulate, ws, 0, AlgorithmOf(kernel));
  } else if (IsBlocked8(kernel)) {
    BlockedConvInputGradientStride2(s, weight, g, din, accumulate, ws);
  } else if (IsBlocked16(kernel) && s.stride == 1) {
    lanes16::BlockedConvInputGradient(s, weight, g, din, accumulate, ws, 0, AlgorithmOf(kernel));
  } else if (IsBlocked16(kernel)) {
    lanes16::BlockedConvInputGradientStride2(s, weight, g, din, accumulate, ws);
  } else if (kernel == ConvKernel::kGemm) {
    Conv2dInputGradientGemm(s, weight, g, din, accumulate, ws);
  } else if (kernel == ConvKernel::kRowsIm2col) {
    InputGradientIm2col(s, weight, g_rows, din, accumulate, ws);
  } else if (s.stride == 1) {
    InputGradientStride1(s, weight, g, din, accumulate, ws);
  } else {
    InputGradientStride2(s, weight, g, din, accumulate, ws);
  }
}

// g (N, Co, Ho, Wo) as (Co, N Ho Wo) rows in ws->gradient, for the kRowsIm2col passes.
const float* GradientRows(const Conv2dShape& s, const float* g, ConvWorkspace* ws) {
  const std::size_t out_plane = static_cast<std::size_t>(s.out_height()) * s.out_width();
  ws->gradient.Resize(static_cast<std::size_t>(s.out_channels) * s.batch * out_plane);
  BatchToRows(g, s.batch, s.out_channels, out_plane, ws->gradient.data());
  return ws->gradient.data();
}

void BackwardWith(ConvKernel dw_kernel, ConvKernel din_kernel, const Conv2dShape& s, const float* in,
                  const float* weight, const float* g, float* din, bool accumulate_din, float* dweight,
                  ConvWorkspace* ws) {
  const bool din_rows = din != nullptr && din_kernel == ConvKernel::kRowsIm2col;
  const float* g_rows = dw_kernel == ConvKernel::kRowsIm2col || din_rows ? GradientRows(s, g, ws) : nullptr;
  // Both passes blocked at stride 1: g is copied into the blocked layout once.
  if (din != nullptr && s.stride == 1) {
    if (IsBlocked8(dw_kernel) && IsBlocked8(din_kernel))
      return BlockedConvBackward(s, in, weight, g, din, accumulate_din, dweight, ws, 0, AlgorithmOf(dw_kernel),
                                 AlgorithmOf(din_kernel));
    if (IsBlocked16(dw_kernel) && IsBlocked16(din_kernel))
      return lanes16::BlockedConvBackward(s, in, weight, g, din, accumulate_din, dweight, ws, 0,
                                          AlgorithmOf(dw_kernel), AlgorithmOf(din_kernel));
  }
  WeightGradientWith(dw_kernel, s, in, g, g_rows, dweight, ws);
  if (din != nullptr) InputGradientWith(din_kernel, s, weight, g, g_rows, din, accumulate_din, ws);
}

void ForwardFast(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                 ConvWorkspace* ws) {
  ForwardWith(KernelFor(s, ConvPass::kForward), s, in, weight, bias, out, ws);
}

void BackwardFast(const Conv2dShape& s, const float* in, const float* weight, const float* g, float* din,
                  bool accumulate_din, float* dweight, ConvWorkspace* ws) {
  const ConvKernel dw_kernel = KernelFor(s, ConvPass::kWeightGradient);
  // The first layer has no dL/din: its kernel is neither measured nor recorded.
  const ConvKernel din_kernel = din != nullptr ? KernelFor(s, ConvPass::kInputGradient) : dw_kernel;
  BackwardWith(dw_kernel, din_kernel, s, in, weight, g, din, accumulate_din, dweight, ws);
}

// The fused upconv passes on 8-lane (wide false) or 16-lane blocks.
void UpsampledForwardWith(bool wide, const Conv2dShape& s, const float* x, const float* weight, const float* bias,
                          float* out, ConvWorkspace* ws) {
  if (wide) return lanes16::BlockedUpsampledConvForward(s, x, weight, bias, out, ws);
  BlockedUpsampledConvForward(s, x, weight, bias, out, ws);
}
void UpsampledBackwardWith(bool wide, const Conv2dShape& s, const float* x, const float* weight, const float* g,
                           float* dx, bool accumulate, float* dweight, ConvWorkspace* ws) {
  if (wide) return lanes16::BlockedUpsampledConvBackward(s, x, weight, g, dx, accumulate, dweight, ws);
  BlockedUpsampledConvBackward(s, x, weight, g, dx, accumulate, dweight, ws);
}

// Deterministic scratch values in [-0.5, 0.5): the kernels' speed does not depend on them,
// and no NaN or denormal slows one candidate down.
void FillScratch(float* data, std::size_t n, std::uint32_t seed) {
  std::uint32_t x = seed * 2654435761u + 1u;
  for (std::size_t i = 0; i < n; ++i) {
    x = x * 1664525u + 1013904223u;
    data[i] = static_cast<float>(x >> 8) * (1.0f / 16777216.0f) - 0.5f;
  }
}

// Runs one pass with `kernel` (or, for kUpsampledFused, the fused pass or upsample + the
// convolution's own passes) on scratch buffers of s: one untimed run, then at least 3 timed
// ones and at least 20 ms of them (at most 50); the fastest run's seconds.
double TimePass(const Conv2dShape& s, ConvPass pass, ConvKernel kernel) {
  const std::size_t in_count = s.in_count(), out_count = s.out_count(), weights = s.weight_count();
  AlignedBuffer<float> in, weight, bias, out, g, din, dweight, dbias, up, dup;
  in.Resize(in_count);
  weight.Resize(weights);
  bias.Resize(static_cast<std::size_t>(s.out_channels));
  out.Resize(out_count);
  g.Resize(out_count);
  din.Resize(in_count);
  dweight.Resize(weights);
  dbias.Resize(static_cast<std::size_t>(s.out_channels));
  FillScratch(in.data(), in_count, 1);
  FillScratch(weight.data(), weights, 2);
  FillScratch(bias.data(), bias.size(), 3);
  FillScratch(g.data(), out_count, 4);
  std::fill(dweight.data(), dweight.data() + weights, 0.0f);
  std::fill(dbias.data(), dbias.data() + dbias.size(), 0.0f);
  ConvWorkspace ws;
  const float* g_rows = nullptr;
  if (kernel == ConvKernel::kRowsIm2col && pass != ConvPass::kForward) g_rows = GradientRows(s, g.data(), &ws);
  const std::size_t x_planes = static_cast<std::size_t>(s.batch) * s.in_channels;
  const auto run = [&] {
    switch (pass) {
      case ConvPass::kForward:
        ForwardWith(kernel, s, in.data(), weight.data(), bias.data(), out.data(), &ws);
        break;
      case ConvPass::kWeightGradient:
        WeightGradientWith(kernel, s, in.data(), g.data(), g_rows, dweight.data(), &ws);
        break;
      case ConvPass::kInputGradient:
        InputGradientWith(kernel, s, weight.data(), g.data(), g_rows, din.data(), false, &ws);
        break;
      case ConvPass::kUpsampledFused:
        // A whole upconv, forward and backward: x is the first quarter of `in`, dx the first
        // quarter of `din`. g is refilled first: the backward turns dL/dout into dL/dpre in place.
        FillScratch(g.data(), out_count, 4);
        if (kernel == ConvKernel::kFused || kernel == ConvKernel::kFused16) {
          const bool wide = kernel == ConvKernel::kFused16;
          UpsampledForwardWith(wide, s, in.data(), weight.data(), bias.data(), out.data(), &ws);
          ActivationAndBiasBackward(s, out.data(), g.data(), dbias.data());
          UpsampledBackwardWith(wide, s, in.data(), weight.data(), g.data(), din.data(), false, dweight.data(), &ws);
        } else {
          up.Resize(in_count);
          dup.Resize(in_count);
          Upsample2xForward(in.data(), up.data(), x_planes, s.in_height / 2, s.in_width / 2);
          ForwardFast(s, up.data(), weight.data(), bias.data(), out.data(), &ws);
          ActivationAndBiasBackward(s, out.data(), g.data(), dbias.data());
          BackwardFast(s, up.data(), weight.data(), g.data(), dup.data(), false, dweight.data(), &ws);
          Upsample2xBackward(dup.data(), din.data(), x_planes, s.in_height / 2, s.in_width / 2, false);
        }
        break;
    }
  };
  run();
  double best = std::numeric_limits<double>::infinity(), total = 0.0;
  for (int rep = 0; rep < 50 && (rep < 3 || total < 0.02); ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, seconds);
    total += seconds;
  }
  return best;
}

}  // namespace

// The kernels that can run `pass` of s here: every one the rules route some such shape to, and
// the 16-lane blocked passes, where its contract holds (tests/conv_kernel_choice_test.cpp runs
// each against the reference on every layer class of the networks). kBlocked and kBlocked16
// take any odd k, stride 1 or 2, any channel counts (the last 8- or 16-block zero-padded) and
// width for all three passes (the stride-2 dL/din by BlockedConvInputGradientStride2); the
// row kernels mask their borders and take any row up to kMaxRowColumns. The Co >= 16,
// Wo >= 16 (kBlocked, kBlocked16) and Wo >= 32 (kRowsDirect) bounds only skip shapes where
// the rules never found them faster.
std::vector<ConvKernel> ConvKernelCandidates(const Conv2dShape& s, ConvPass pass) {
  if (pass == ConvPass::kUpsampledFused) {
    std::vector<ConvKernel> kernels;
    if (BlockedUpsampledConvAvailable(s)) kernels.push_back(ConvKernel::kFused);
    if (lanes16::BlockedUpsampledConvAvailable(s)) kernels.push_back(ConvKernel::kFused16);
    kernels.push_back(ConvKernel::kUnfused);
    return kernels;
  }
  std::vector<ConvKernel> kernels;
  const bool blockable = s.out_channels >= 16 && s.out_width() >= 16;
  // Winograd runs the forward and dW, and the dL/din at stride 1 (BlockedConvWinogradPossible).
  const bool winograd_pass = pass != ConvPass::kInputGradient || s.stride == 1;
  const bool input_gradient = pass == ConvPass::kInputGradient;
  if (blockable && BlockedConvAvailable(s)) {
    kernels.push_back(ConvKernel::kBlocked);
    if (winograd_pass && BlockedConvWinogradPossible(s, input_gradient)) kernels.push_back(ConvKernel::kWinograd);
  }
  if (blockable && lanes16::BlockedConvAvailable(s)) {
    kernels.push_back(ConvKernel::kBlocked16);
    if (winograd_pass && lanes16::BlockedConvWinogradPossible(s, input_gradient))
      kernels.push_back(ConvKernel::kWinograd16);
  }
  // The two im2col kernels form a (Ci k k) x (N Ho Wo) matrix: on the wide rows, where the
  // rules never take them, only while it stays within 256 MB (the paper net's full-scale
  // layers at batch 4 would need 0.3-0.8 GB for a pass that cannot win there).
  const double columns = static_cast<double>(s.in_channels) * s.kernel * s.kernel * s.batch * s.out_height() *
                         s.out_width();
  const bool im2col = s.out_width() <= 128 || columns <= static_cast<double>(1 << 26);
  if (im2col) kernels.push_back(ConvKernel::kGemm);
  if (s.out_width() >= 32) kernels.push_back(ConvKernel::kRowsDirect);
  if (im2col) kernels.push_back(ConvKernel::kRowsIm2col);
  return kernels;
}

// Under ConvPrecision::kBf16 every pass is conv2d_bf16.h's, measured or not: the precision
// changes what is computed, the kernel choice only how fast.
template <>
void Conv2dForward<float>(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                          ConvWorkspace* ws) {
  s.Validate();
  if (ActiveConvPrecision() == ConvPrecision::kBf16) return Conv2dForwardBf16(s, in, weight, bias, out, ws);
  ForwardFast(s, in, weight, bias, out, ws);
}

template <>
void Conv2dBackward<float>(const Conv2dShape& s, const float* in, const float* weight, const float* out, float* dout,
                           float* din, bool accumulate_din, float* dweight, float* dbias, ConvWorkspace* ws) {
  s.Validate();
  if (ActiveConvPrecision() == ConvPrecision::kBf16)
    return Conv2dBackwardBf16(s, in, weight, out, dout, din, accumulate_din, dweight, dbias, ws);
  ActivationAndBiasBackward(s, out, dout, dbias);
  BackwardFast(s, in, weight, dout, din, accumulate_din, dweight, ws);
}

bool Conv2dUpsampledAvailable(const Conv2dShape& s) { return BlockedUpsampledConvAvailable(s); }

// The routing above (KernelFor; the rule: FuseUpsampling).
// Never under bf16: UpConv then upsamples and runs the bf16 convolution.
bool Conv2dUpsampledFused(const Conv2dShape& s) {
  if (ActiveConvPrecision() == ConvPrecision::kBf16) return false;
  return KernelFor(s, ConvPass::kUpsampledFused) != ConvKernel::kUnfused;
}

namespace {
// A layer fused while fp32 was active must not run its fp32 pass under bf16: UpConv decides at
// Reshape (once per shape), so the precision has to be set before a network's first pass.
void RequireFp32ForFusedPass(const Conv2dShape& s) {
  if (ActiveConvPrecision() == ConvPrecision::kBf16)
    throw std::logic_error("fused upconv " + s.ToString() +
                           " under bf16: the network was shaped under fp32; set the precision before its first pass");
}
// The fused pass chosen for s: on 16-lane blocks where the choice says so.
bool WideFusedPass(const Conv2dShape& s) { return KernelFor(s, ConvPass::kUpsampledFused) == ConvKernel::kFused16; }
}  // namespace

void Conv2dUpsampledForward(const Conv2dShape& s, const float* x, const float* weight, const float* bias, float* out,
                            ConvWorkspace* ws) {
  s.Validate();
  if (!Conv2dUpsampledAvailable(s)) throw std::logic_error("Conv2dUpsampledForward: no fused pass for " + s.ToString());
  RequireFp32ForFusedPass(s);
  UpsampledForwardWith(WideFusedPass(s), s, x, weight, bias, out, ws);
}

void Conv2dUpsampledBackward(const Conv2dShape& s, const float* x, const float* weight, const float* out, float* dout,
                             float* dx, bool accumulate_dx, float* dweight, float* dbias, ConvWorkspace* ws) {
  s.Validate();
  if (!Conv2dUpsampledAvailable(s)) throw std::logic_error("Conv2dUpsampledBackward: no fused pass for " + s.ToString());
  RequireFp32ForFusedPass(s);
  ActivationAndBiasBackward(s, out, dout, dbias);
  UpsampledBackwardWith(WideFusedPass(s), s, x, weight, dout, dx, accumulate_dx, dweight, ws);
}

#endif  // ZDEPTH_SIMD_KERNELS

}  // namespace zdepth::nn
