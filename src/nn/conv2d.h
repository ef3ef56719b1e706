#ifndef ZDEPTH_SRC_NN_CONV2D_H_
#define ZDEPTH_SRC_NN_CONV2D_H_

// 2-D convolution layer with zero "same" padding p = k / 2, stride 1 or 2, bias and a fused
// activation epilogue (ELU for the encoder/decoder convs, 0.3 sigmoid for the disparity
// heads; paper, Fig. "network1"):
//   pre(n, o, y, x) = b(o) + sum_{i, ky, kx} W(o, i, ky, kx) in(n, i, s y + ky - p, s x + kx - p)
//   out = act(pre)                                      (taps outside the image read 0)
// Shapes: in (N, Ci, H, W), W (Co, Ci, k, k), b (Co), out (N, Co, Ho, Wo) with
// Ho = (H + 2p - k) / s + 1 (= ceil(H / s) for odd k).
//
// Conv2dForward / Conv2dBackward are templates on the scalar. double (gradient checks) runs
// the plain loops of conv2d_reference.h; float runs the vector kernels of the active layout
// (ConvLayout below: the row kernels of conv_kernels.h, direct row convolution for wide layers
// and im2col + the same register-tiled kernel for the coarse ones; or the channel-blocked
// layout of conv_blocked.h with im2col + GEMM, conv2d_gemm.h, for the mid-sized layers),
// which the tests compare against the reference. The workspace holds their
// scratch buffers; it only grows, so after the first step nothing touches the heap.

#include <cstddef>
#include <string>

#include "src/nn/activation.h"
#include "src/nn/aligned_buffer.h"

namespace zdepth::nn {

struct Conv2dShape {
  int batch = 1;
  int in_channels = 0, in_height = 0, in_width = 0;
  int out_channels = 0, kernel = 3, stride = 1;
  Activation activation = Activation::kIdentity;
  double activation_scale = 1.0;  // sigmoid's s (the disparity heads' 0.3)

  static Conv2dShape Make(int batch, int in_channels, int in_height, int in_width, int out_channels, int kernel,
                          int stride, Activation activation = Activation::kIdentity, double activation_scale = 1.0) {
    return Conv2dShape{batch, in_channels, in_height, in_width, out_channels, kernel, stride, activation,
                       activation_scale};
  }

  int pad() const { return kernel / 2; }
  int out_height() const { return (in_height + 2 * pad() - kernel) / stride + 1; }
  int out_width() const { return (in_width + 2 * pad() - kernel) / stride + 1; }
  std::size_t weight_count() const {
    return static_cast<std::size_t>(out_channels) * in_channels * kernel * kernel;
  }
  std::size_t in_count() const { return static_cast<std::size_t>(batch) * in_channels * in_height * in_width; }
  std::size_t out_count() const { return static_cast<std::size_t>(batch) * out_channels * out_height() * out_width(); }
  // Multiply-accumulates of the forward pass (bias adds not counted, as the peer counts).
  double macs() const { return static_cast<double>(out_count()) * in_channels * kernel * kernel; }
  // Output columns [x0, x1) whose tap kx lies inside the input row: 0 <= stride x + kx - p < W.
  void ValidColumns(int kx, int* x0, int* x1) const;
  // Throws std::invalid_argument naming the bad field.
  void Validate() const;
  std::string ToString() const;
};

// Grow-only scratch of the float kernels (packed weights, im2col columns, phase buffers).
struct ConvWorkspace {
  AlignedBuffer<float> packed;
  AlignedBuffer<float> columns;
  AlignedBuffer<float> staging;
  AlignedBuffer<float> gradient;
  AlignedBuffer<float> winograd;  // Winograd's transformed weights, tiles and products; the fused upconv's parity dW
  std::size_t allocations() const {
    return packed.allocations() + columns.allocations() + staging.allocations() + gradient.allocations() +
           winograd.allocations();
  }
};

// in (N, Ci, H, W), weight (Co, Ci, k, k), bias (Co) -> out (N, Co, Ho, Wo), overwritten.
template <typename T>
void Conv2dForward(const Conv2dShape& s, const T* in, const T* weight, const T* bias, T* out, ConvWorkspace* ws);

// out: the forward output (for act'); dout (N, Co, Ho, Wo): dL/dout on entry, dL/dpre on exit.
// dweight (Co, Ci, k, k) and dbias (Co) are accumulated into; din (N, Ci, H, W) may be null
// (first layer), else it is overwritten, or added to when accumulate_din is set (a tensor
// read by several layers).
template <typename T>
void Conv2dBackward(const Conv2dShape& s, const T* in, const T* weight, const T* out, T* dout, T* din,
                    bool accumulate_din, T* dweight, T* dbias, ConvWorkspace* ws);

// Which kernel runs each float pass is measured once per shape and pass by default
// (conv_kernel_choice.h); the layout below is the `rules` policy's table, the one the test
// suite runs. The kernels the float passes run on (where ZDEPTH_SIMD_KERNELS, simd.h):
// - kRows: the row kernels (conv_kernels.h) at the build's vector width (16 lanes on AVX-512,
//   8 on AVX2), im2col for the coarse layers;
// - kBlocked: the AVX2 channel-blocked layout (conv_blocked.h: Winograd, the fused upconv)
//   and im2col + GEMM (conv2d_gemm.h) where each was measured faster, the row kernels for
//   the rest.
// Default: kBlocked on AVX2, and on AVX-512 CPUs that execute a 512-bit FMA as two 256-bit
// halves (AMD Zen 4, CPUID family 0x19), where 8-lane kernels reach the same FMA peak and
// the blocked passes' fewer multiplies decide; kRows on the other AVX-512 CPUs (Zen 5, Intel
// Xeon: full-width units). The environment variable ZDEPTH_CONV_LAYOUT=rows|blocked
// overrides the default; SetConvLayout too (tests, benchmarks). Either selects the `rules`
// policy (ConvLayoutIsExplicit). Each pass reads the layout as it routes, so it should not be
// changed while passes run.
enum class ConvLayout { kRows, kBlocked };
ConvLayout ActiveConvLayout();
void SetConvLayout(ConvLayout layout);
const char* ConvLayoutName(ConvLayout layout);
// Whether SetConvLayout was called or ZDEPTH_CONV_LAYOUT is set.
bool ConvLayoutIsExplicit();

// The convolution s applied to u = nearest_x2(x), x (N, Ci, s.in_height / 2, s.in_width / 2),
// in one pass that never forms u (conv_blocked.h: 16 multiplies per 2 x 2 outputs instead of
// 36), where Conv2dUpsampledAvailable(s) (AVX2 builds; 3x3 stride 1, even sizes; else they
// throw std::logic_error). Same contracts as Conv2dForward / Conv2dBackward, with din replaced
// by dx (N, Ci, H / 2, W / 2), the gradient through the upsampling. Conv2dUpsampledFused(s):
// whether the decoder (UpConv) takes this pass, where it was measured faster than upsampling
// then convolving.
bool Conv2dUpsampledAvailable(const Conv2dShape& s);
bool Conv2dUpsampledFused(const Conv2dShape& s);
void Conv2dUpsampledForward(const Conv2dShape& s, const float* x, const float* weight, const float* bias, float* out,
                            ConvWorkspace* ws);
void Conv2dUpsampledBackward(const Conv2dShape& s, const float* x, const float* weight, const float* out, float* dout,
                             float* dx, bool accumulate_dx, float* dweight, float* dbias, ConvWorkspace* ws);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV2D_H_
