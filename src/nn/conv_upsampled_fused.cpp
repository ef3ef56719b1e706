// Nearest x2 upsampling fused into the 3x3 convolution, in the channel-blocked layout
// (conv_blocked_layout.h), for the decoder's upconvs.
// The 3x3 "same" convolution of u = nearest_x2(x), x (N, Ci, h, w), without u: output
// (2 y + dy, 2 x + dx) reads u rows 2 y + dy + ky - 1, i.e. x rows y + floor((dy + ky - 1) / 2),
// two distinct rows per parity dy. So each output parity (dy, dx) is a 2 x 2 correlation of x
// (padded by 1, taps at offset (dy, dx)) with summed weights
//   W_p(o, i, ty, tx) = sum of W(o, i, ky, kx) over PhaseTap(dy, ky) = ty, PhaseTap(dx, kx) = tx,
// 16 multiplies per 2 x 2 outputs instead of 36, on a quarter of the pixels. Each parity runs
// on the direct blocked kernels (BlockedCore, WeightGradientCore: conv_blocked_direct.cpp).
#include "src/nn/conv_blocked.h"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "src/nn/conv_blocked_layout.h"

namespace zdepth::nn {

#if ZDEPTH_BLOCKED_BUILT

using ZDEPTH_BLOCKED_NS::Blocked;
using ZDEPTH_BLOCKED_NS::BlockedCore;
using ZDEPTH_BLOCKED_NS::Blocks;
using ZDEPTH_BLOCKED_NS::FromBlocked;
using ZDEPTH_BLOCKED_NS::kB;
using ZDEPTH_BLOCKED_NS::MakeBlocked;
using ZDEPTH_BLOCKED_NS::PackWeights;
using ZDEPTH_BLOCKED_NS::ToBlocked;
using ZDEPTH_BLOCKED_NS::WeightGradientCore;

namespace {

int PhaseTap(int d, int k) { return (d + k + 1) / 2 - d; }

// W_p of parity p = 2 dy + dx for weight (Co, Ci, 3, 3).
float PhaseWeight(const float* weight, int Ci, int p, int o, int i, int ty, int tx) {
  const int dy = p / 2, dx = p % 2;
  const float* w = weight + (static_cast<std::size_t>(o) * Ci + i) * 9;
  float sum = 0.0f;
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx)
      if (PhaseTap(dy, ky) == ty && PhaseTap(dx, kx) == tx) sum += w[ky * 3 + kx];
  return sum;
}

// The x blocked with padding 1, and the 2 x 2 problem (out_height = h, out_width = w) of every parity.
Blocked UpsampledBlocked(const Conv2dShape& s) {
  Blocked b = MakeBlocked(s.batch, s.in_channels, s.out_channels, s.in_height / 2, s.in_width / 2, 3, 1);
  b.k = b.kh = b.kw = 2;
  return b;
}

// out (N, Co, 2h, 2w) from the 4 parities' blocked outputs (p = 2 dy + dx, each blocked as b,
// p_floats apart) + bias, then act on each row while it is in L1.
void FromParities(const float* out_b, std::size_t p_floats, const Blocked& b, int channels, const float* bias,
                  float* out, Activation act, float act_scale) {
  const int blocks = Blocks(channels), H = 2 * b.out_height, W = 2 * b.out_width;
  const std::int64_t rows = static_cast<std::int64_t>(b.images) * blocks * H;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int Y = static_cast<int>(r % H), cb = static_cast<int>((r / H) % blocks);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(H) * blocks));
    const float* row0 = out_b + 2 * (Y % 2) * p_floats + n * b.out_image() +
                        ((static_cast<std::size_t>(cb) * b.out_height + Y / 2) * b.out_width) * kB;
    const float* row1 = row0 + p_floats;
    for (int c = 0; c < kB; ++c) {
      const int ch = cb * kB + c;
      if (ch >= channels) break;
      float* dst = out + ((static_cast<std::size_t>(n) * channels + ch) * H + Y) * W;
      const float bv = bias != nullptr ? bias[ch] : 0.0f;
      for (int x = 0; x < b.out_width; ++x) {
        dst[2 * x] = row0[static_cast<std::size_t>(x) * kB + c] + bv;
        dst[2 * x + 1] = row1[static_cast<std::size_t>(x) * kB + c] + bv;
      }
      if (act != Activation::kIdentity) ActivationForward<float>(act, dst, dst, W, act_scale);
    }
  }
}

// g (N, Co, 2h, 2w) -> gs (blocked as gs: N, 4 g_blocks, h + 2, w + 2, kB), block p g_blocks + cb holding
// parity p's g(o, 2 y + dy, 2 x + dx) at row y + 1 + dy, column x + 1 + dx (zero elsewhere):
// dL/dx then reads every parity at one offset (1, 1).
void ToBlockedParities(const float* g, int channels, const Blocked& gs, int g_blocks, float* gs_b) {
  const int h = gs.out_height, w = gs.out_width, H = 2 * h, W = 2 * w;
  const std::int64_t rows = static_cast<std::int64_t>(gs.images) * gs.in_blocks * gs.padded_height;
#pragma omp parallel for schedule(static)
  for (std::int64_t r = 0; r < rows; ++r) {
    const int R = static_cast<int>(r % gs.padded_height), sb = static_cast<int>((r / gs.padded_height) % gs.in_blocks);
    const int n = static_cast<int>(r / (static_cast<std::int64_t>(gs.padded_height) * gs.in_blocks));
    const int p = sb / g_blocks, cb = sb % g_blocks, dy = p / 2, dx = p % 2;
    float* dst = gs_b + static_cast<std::size_t>(r) * gs.padded_width * kB;
    std::memset(dst, 0, sizeof(float) * gs.padded_width * kB);
    const int y = R - 1 - dy;
    if (y < 0 || y >= h) continue;
    for (int c = 0; c < kB; ++c) {
      const int ch = cb * kB + c;
      if (ch >= channels) break;
      const float* src = g + ((static_cast<std::size_t>(n) * channels + ch) * H + 2 * y + dy) * W + dx;
      float* d = dst + static_cast<std::size_t>(1 + dx) * kB + c;
      for (int x = 0; x < w; ++x) d[static_cast<std::size_t>(x) * kB] = src[2 * x];
    }
  }
}

}  // namespace

namespace ZDEPTH_BLOCKED_API_NS {

bool BlockedUpsampledConvAvailable(const Conv2dShape& s) {
  return s.kernel == 3 && s.stride == 1 && s.in_height % 2 == 0 && s.in_width % 2 == 0;
}

void BlockedUpsampledConvForward(const Conv2dShape& s, const float* x, const float* weight, const float* bias,
                                 float* out, ConvWorkspace* ws) {
  const int Ci = s.in_channels, Co = s.out_channels;
  const Blocked b = UpsampledBlocked(s);
  const std::size_t w_floats = b.weight_block() * b.out_blocks, p_floats = b.out_image() * b.images;
  ws->columns.Resize(b.in_image() * b.images);
  ws->packed.Resize(4 * w_floats);
  ws->staging.Resize(4 * p_floats);
  ToBlocked(x, Ci, b.out_height, b.out_width, b, ws->columns.data());
  for (int p = 0; p < 4; ++p) {
    Blocked bp = b;
    bp.origin_y = p / 2;
    bp.origin_x = p % 2;
    float* packed = ws->packed.data() + p * w_floats;
    PackWeights(Co, Ci, bp, [&](int o, int i, int ty, int tx) { return PhaseWeight(weight, Ci, p, o, i, ty, tx); },
                packed);
    BlockedCore(bp, ws->columns.data(), packed, ws->staging.data() + p * p_floats);
  }
  FromParities(ws->staging.data(), p_floats, b, Co, bias, out, s.activation, static_cast<float>(s.activation_scale));
}

void BlockedUpsampledConvBackward(const Conv2dShape& s, const float* x, const float* weight, const float* g,
                                  float* dx, bool accumulate, float* dweight, ConvWorkspace* ws) {
  const int Ci = s.in_channels, Co = s.out_channels, g_blocks = Blocks(Co);
  const Blocked b = UpsampledBlocked(s);
  // The parities of g stacked as 4 g_blocks input blocks of dL/dx's 2 x 2 correlation (Ci outputs).
  Blocked gs = MakeBlocked(s.batch, 4 * g_blocks * kB, Ci, b.out_height, b.out_width, 3, 1);
  gs.k = gs.kh = gs.kw = 2;
  gs.origin_y = gs.origin_x = 1;
  ws->columns.Resize(b.in_image() * b.images);
  ws->staging.Resize(gs.in_image() * gs.images);
  ToBlocked(x, Ci, b.out_height, b.out_width, b, ws->columns.data());
  ToBlockedParities(g, Co, gs, g_blocks, ws->staging.data());
  // dW_p(o, i, ty, tx) = sum over y, x of g_p(o, y, x) x(i, y + dy + ty - 1, x + dx + tx - 1): the
  // blocked dW of each parity, then dW(o, i, ky, kx) += dW_p(o, i, PhaseTap(dy, ky), PhaseTap(dx, kx)) over p.
  const std::size_t dw_parity_floats = static_cast<std::size_t>(Co) * Ci * 4;
  ws->winograd.Resize(4 * dw_parity_floats);
  float* dw_parities = ws->winograd.data();
  std::memset(dw_parities, 0, sizeof(float) * 4 * dw_parity_floats);
  Conv2dShape s2 = s;
  s2.kernel = 2;
  const std::size_t gplane = static_cast<std::size_t>(gs.padded_height) * gs.padded_width * kB;
  for (int p = 0; p < 4; ++p) {
    // Both read from the parity's origin (dy, dx): x rows y + dy + ty, g's stacked row y + 1 + dy.
    const float* xp = ws->columns.data() + (static_cast<std::size_t>(p / 2) * b.padded_width + p % 2) * kB;
    const float* gp = ws->staging.data() + p * g_blocks * gplane +
                      (static_cast<std::size_t>(p / 2) * gs.padded_width + p % 2) * kB;
    WeightGradientCore(s2, b, xp, gs, 1, gp, dw_parities + p * dw_parity_floats, &ws->packed);
  }
#pragma omp parallel for schedule(static)
  for (int o = 0; o < Co; ++o)
    for (int i = 0; i < Ci; ++i) {
      const std::size_t at = static_cast<std::size_t>(o) * Ci + i;
      for (int p = 0; p < 4; ++p)
        for (int ky = 0; ky < 3; ++ky)
          for (int kx = 0; kx < 3; ++kx)
            dweight[at * 9 + ky * 3 + kx] +=
                dw_parities[p * dw_parity_floats + at * 4 + PhaseTap(p / 2, ky) * 2 + PhaseTap(p % 2, kx)];
    }
  if (dx == nullptr) return;
  // dx(i, r, c) = sum over p, o and (t, u) of W_p(o, i, 1 - t, 1 - u) gs(p, o, r + 1 + t, c + 1 + u).
  ws->packed.Resize(gs.weight_block() * gs.out_blocks);
  PackWeights(Ci, 4 * g_blocks * kB, gs,
              [&](int i, int sc, int t, int u) {
                const int p = sc / (g_blocks * kB), o = sc % (g_blocks * kB);
                return o < Co ? PhaseWeight(weight, Ci, p, o, i, 1 - t, 1 - u) : 0.0f;
              },
              ws->packed.data());
  ws->gradient.Resize(gs.out_image() * gs.images);
  BlockedCore(gs, ws->staging.data(), ws->packed.data(), ws->gradient.data());
  FromBlocked(ws->gradient.data(), gs, Ci, b.out_height, b.out_width, nullptr, accumulate, dx);
}

}  // namespace ZDEPTH_BLOCKED_API_NS

#else  // not built: stubs, never routed to (Available is false)

namespace ZDEPTH_BLOCKED_API_NS {

bool BlockedUpsampledConvAvailable(const Conv2dShape&) { return false; }
void BlockedUpsampledConvForward(const Conv2dShape&, const float*, const float*, const float*, float*,
                                 ConvWorkspace*) {}
void BlockedUpsampledConvBackward(const Conv2dShape&, const float*, const float*, const float*, float*, bool, float*,
                                  ConvWorkspace*) {}

}  // namespace ZDEPTH_BLOCKED_API_NS

#endif

}  // namespace zdepth::nn
