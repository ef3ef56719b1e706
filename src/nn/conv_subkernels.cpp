// 5x5 and 7x7 convolutions as 3x3 sub-kernels for Winograd F(2x2, 3x3) (conv_winograd.cpp):
// the weight side of the split (conv_blocked_layout.h).
// A k x k kernel with k = 2 S + 1 (5, 7) is split into S x S 3 x 3 sub-kernels at even
// offsets (2 a, 2 b), a, b < S: taps 0..2 in the first, then 2 a + 1 and 2 a + 2 in sub-kernel a
// (its first tap, 2 a, belongs to sub-kernel a - 1 and is zero here). Offsets of whole tiles
// mean every sub-kernel reads the same transformed tiles, shifted by (a, b) on the tile grid,
// so the 16 GEMMs become S x S-tap blocked convolutions over that grid:
// 16 S^2 products per 2 x 2 outputs against 4 k^2 multiplies (5 x 5: 64 against 100,
// 7 x 7: 144 against 196). The tile grid has S - 1 more rows and columns than the outputs'.
// Here: the weights of each sub-kernel transformed (G g G^T) and packed as S x S taps (S = 1,
// the 3x3 kernels, is the plain Winograd weight transform), and the dW of each sub-kernel
// (A^T M A) added back into the k x k taps it owns.
#include "src/nn/conv_blocked_layout.h"


#include <algorithm>
#include <cstddef>

namespace zdepth::nn {

#if ZDEPTH_BLOCKED_BUILT

namespace ZDEPTH_BLOCKED_NS {
namespace {

// WinogradWeights (conv_blocked_layout.h) for either kind of taps.
template <typename F>
void TransformSubKernels(int out_channels, int in_channels, const Blocked& vb, const F& value, float* packed,
                         std::size_t pack_floats) {
  // A run's kB output channels in the kB lanes: the 9 taps gathered, G g G^T as vector arithmetic.
  ForEachPackedRun(vb, [&](int out_block, int i, int sa, int sb, std::size_t at) {
    const int valid = std::clamp(out_channels - out_block * kB, 0, i < in_channels ? kB : 0);
    const int o0 = out_block * kB;
    // Tap (p, q) of the run's sub-kernel in the kB lanes; a full run is built in registers (kB
    // scalar stores read back as one vector would stall on store forwarding).
    auto tap = [&](int p, int q) {
      if ((p == 0 && sa > 0) || (q == 0 && sb > 0) || valid == 0) return VZero();  // sub-kernel sa - 1's
      const int ky = 2 * sa + p, kx = 2 * sb + q;
      if (valid == kB) return VFromLanes([&](int o) { return value(o0 + o, i, ky, kx); });
      alignas(64) float g[kB] = {};
      for (int o = 0; o < valid; ++o) g[o] = value(o0 + o, i, ky, kx);
      return VLoad(g);
    };
    const BVec half = VSet1(0.5f);
    BVec gg[4][3];
    for (int x = 0; x < 3; ++x) {
      const BVec g0 = tap(0, x), g1 = tap(1, x), g2 = tap(2, x);
      const BVec s02 = VAdd(g0, g2);
      gg[0][x] = g0;
      gg[1][x] = VMul(half, VAdd(s02, g1));
      gg[2][x] = VMul(half, VSub(s02, g1));
      gg[3][x] = g2;
    }
    for (int r = 0; r < 4; ++r) {
      const BVec s02 = VAdd(gg[r][0], gg[r][2]);
      VStore(packed + (4 * r + 0) * pack_floats + at, gg[r][0]);
      VStore(packed + (4 * r + 1) * pack_floats + at, VMul(half, VAdd(s02, gg[r][1])));
      VStore(packed + (4 * r + 2) * pack_floats + at, VMul(half, VSub(s02, gg[r][1])));
      VStore(packed + (4 * r + 3) * pack_floats + at, gg[r][2]);
    }
  });
}

}  // namespace

void WinogradWeights(int out_channels, int in_channels, const Blocked& vb, const LayerTaps& value, float* packed,
                     std::size_t pack_floats) {
  TransformSubKernels(out_channels, in_channels, vb, value, packed, pack_floats);
}

void WinogradWeights(int out_channels, int in_channels, const Blocked& vb, const MirroredTaps& value, float* packed,
                     std::size_t pack_floats) {
  TransformSubKernels(out_channels, in_channels, vb, value, packed, pack_floats);
}

void AddSubKernelWeightGradients(const float* m, std::size_t m_floats, int out_channels, int in_channels, int k,
                                 float* dweight) {
  const int Ci = in_channels, Co = out_channels, S = SubKernels(k);
#pragma omp parallel for schedule(static)
  for (int o = 0; o < Co; ++o)
    for (int i = 0; i < Ci; ++i)
      for (int sa = 0; sa < S; ++sa)
        for (int sb = 0; sb < S; ++sb) {
          const std::size_t at = ((static_cast<std::size_t>(o) * Ci + i) * S + sa) * S + sb;
          float x[4][4], t[3][4];
          for (int xi = 0; xi < 16; ++xi) x[xi / 4][xi % 4] = m[xi * m_floats + at];
          for (int c = 0; c < 4; ++c) {
            t[0][c] = x[0][c] + x[1][c] + x[2][c];
            t[1][c] = x[1][c] - x[2][c];
            t[2][c] = x[1][c] + x[2][c] + x[3][c];
          }
          float* dst = dweight + (static_cast<std::size_t>(o) * Ci + i) * k * k;
          for (int ky = 0; ky < 3; ++ky) {
            const float row[3] = {t[ky][0] + t[ky][1] + t[ky][2], t[ky][1] - t[ky][2], t[ky][1] + t[ky][2] + t[ky][3]};
            if (ky == 0 && sa > 0) continue;  // tap 2 sa belongs to sub-kernel sa - 1
            for (int kx = 0; kx < 3; ++kx)
              if (kx > 0 || sb == 0) dst[(2 * sa + ky) * k + 2 * sb + kx] += row[kx];
          }
        }
}

}  // namespace ZDEPTH_BLOCKED_NS

#endif  // ZDEPTH_BLOCKED_BUILT

}  // namespace zdepth::nn
