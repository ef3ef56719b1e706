// The passes of the channel-blocked convolution (conv_blocked.h), declared in the namespace of
// one vector width: conv_blocked.h includes this file in zdepth::nn::lanes8 and
// zdepth::nn::lanes16, the two compilations of the blocked sources (conv_blocked_vector.h).
// No include guard, and no include: it is meant to be read twice, inside a namespace.

// Built (lanes8: AVX2 + FMA; lanes16: AVX-512F) and meant for this shape: an odd kernel, stride
// 1 or 2 (the stride-2 dL/din by BlockedConvInputGradientStride2).
bool BlockedConvAvailable(const Conv2dShape& s);

// Same contracts as the passes of Conv2dForward / Conv2dBackward (conv2d.h). 3x3, 5x5 and 7x7
// stride 1 with even H and W (the forward and dL/din) run as Winograd F(2x2, 3x3): 16 channel
// GEMMs on transformed 4x4 tiles (5x5 and 7x7 as 2 x 2 and 3 x 3 sub-kernels of 3x3 at even
// offsets, sharing the tiles), in bands of tile rows whose transformed tiles take at most
// winograd_band_floats floats (0: the default, L3-sized; tests pass small bands).
// `algorithm` (conv_blocked.h): Winograd or the direct kernels, by the bounds below or forced.
void BlockedConvForward(const Conv2dShape& s, const float* in, const float* weight, const float* bias, float* out,
                        ConvWorkspace* ws, std::size_t winograd_band_floats = 0,
                        BlockedAlgorithm algorithm = BlockedAlgorithm::kAuto);
// Whether BlockedConvForward and dW (input_gradient false) or the stride-1 dL/din (true) of s
// run as Winograd: 3x3, 5x5 or 7x7 stride 1, even H and W, >= 32 channels on both sides, >= 32
// tiles of 2 x 2 (the dW: >= 128, on AVX-512VL builds >= 256).
bool BlockedConvUsesWinograd(const Conv2dShape& s, bool input_gradient);
// Whether BlockedConvWeightGradient of s runs as Winograd under kAuto (the bounds above with
// >= 128 tiles, >= 256 on AVX-512VL builds).
bool BlockedConvWeightGradientUsesWinograd(const Conv2dShape& s);
// Whether BlockedAlgorithm::kWinograd runs Winograd for the forward and dW (input_gradient
// false) or the stride-1 dL/din (true): the bounds without the tile counts.
bool BlockedConvWinogradPossible(const Conv2dShape& s, bool input_gradient);
// Stride 1: g = dL/dpre (N, Co, H, W); din (N, Ci, H, W) overwritten or added to.
void BlockedConvInputGradient(const Conv2dShape& s, const float* weight, const float* g, float* din, bool accumulate,
                              ConvWorkspace* ws, std::size_t winograd_band_floats = 0,
                              BlockedAlgorithm algorithm = BlockedAlgorithm::kAuto);

// dweight (Co, Ci, k, k) += sum over images and output pixels of g(o, y, x) in(i, s y + ky - p,
// s x + kx - p), stride 1 or 2; tiles of 3 output blocks x 4 input channels of one tap along
// an output row (12 accumulators; x 8 input channels, 24, on AVX-512VL builds), each (output
// blocks, input block) item owned by one thread.
// Where BlockedConvUsesWinograd(s, false) with >= 128 tiles, as Winograd F(3x3, 2x2) over the
// same 4x4 input tiles (5x5 and 7x7 by the forward's sub-kernels; here and in
// BlockedConvBackward).
void BlockedConvWeightGradient(const Conv2dShape& s, const float* in, const float* g, float* dweight,
                               ConvWorkspace* ws, BlockedAlgorithm algorithm = BlockedAlgorithm::kAuto);

// Stride 2: dL/din as four stride-1 correlations of g with the sub-kernels of each input
// parity (ry, rx), scattered into din(2a + ry, 2b + rx); overwritten or added to.
void BlockedConvInputGradientStride2(const Conv2dShape& s, const float* weight, const float* g, float* din,
                                     bool accumulate, ConvWorkspace* ws);

// Stride 1: dW and dL/din together, with g copied into the blocked layout once.
void BlockedConvBackward(const Conv2dShape& s, const float* in, const float* weight, const float* g, float* din,
                         bool accumulate, float* dweight, ConvWorkspace* ws, std::size_t winograd_band_floats = 0,
                         BlockedAlgorithm dw_algorithm = BlockedAlgorithm::kAuto,
                         BlockedAlgorithm din_algorithm = BlockedAlgorithm::kAuto);

// The 3x3 stride-1 convolution s of u = nearest_x2(x) (s.in_height = 2h, s.in_width = 2w, x
// (N, Ci, h, w)) without u: each output parity (dy, dx) is a 2 x 2 correlation of x with the
// 3 x 3 taps summed per x pixel read, 16 multiplies per 2 x 2 outputs instead of 36. Built
// (as BlockedConvAvailable) and meant for s: 3x3, stride 1, even sizes.
bool BlockedUpsampledConvAvailable(const Conv2dShape& s);
// out (N, Co, 2h, 2w) = act(conv(u, W) + b).
void BlockedUpsampledConvForward(const Conv2dShape& s, const float* x, const float* weight, const float* bias,
                                 float* out, ConvWorkspace* ws);
// g = dL/dpre (N, Co, 2h, 2w); dweight += dL/dW; dx (N, Ci, h, w) = dL/dx through the
// upsampling, overwritten or added to, or null.
void BlockedUpsampledConvBackward(const Conv2dShape& s, const float* x, const float* weight, const float* g,
                                  float* dx, bool accumulate, float* dweight, ConvWorkspace* ws);
