#ifndef ZDEPTH_SRC_NN_UPSAMPLE_H_
#define ZDEPTH_SRC_NN_UPSAMPLE_H_

// Nearest-neighbour x2 upsampling, the "up" of the decoder's upconv (nearest x2 + 3x3 conv)
// and of the coarser disparity fed to the next stage (paper, Fig. "network1").
//   forward   out(n, c, y, x) = in(n, c, y / 2, x / 2)
//   backward  din(n, c, i, j) (+)= sum of dout over the 2x2 block it was copied to

#include <cstddef>

namespace zdepth::nn {

// in: (N, C, H, W)   out: (N, C, 2H, 2W);  planes = N * C
template <typename T>
void Upsample2xForward(const T* in, T* out, std::size_t planes, int height, int width);

// dout: (N, C, 2H, 2W)   din: (N, C, H, W), overwritten or (accumulate) added to
template <typename T>
void Upsample2xBackward(const T* dout, T* din, std::size_t planes, int height, int width, bool accumulate);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_UPSAMPLE_H_
