#ifndef ZDEPTH_SRC_NN_CONCAT_H_
#define ZDEPTH_SRC_NN_CONCAT_H_

// Channel concatenation of the decoder (upconv output, encoder skip, upsampled disparity;
// paper, Fig. "network1", after FlowNet/DispNet).
//   forward   out(n, offset_k + c, y, x) = part_k(n, c, y, x)
//   backward  dpart_k (+)= the matching channel slice of dout

#include <cstddef>

namespace zdepth::nn {

template <typename T>
struct ConcatPart {
  T* data;       // (N, channels, H, W)
  int channels;
};

// parts: (N, C_k, H, W) each   out: (N, sum C_k, H, W)
template <typename T>
void ConcatForward(const ConcatPart<const T>* parts, int count, int batch, std::size_t plane, T* out);

// dout: (N, sum C_k, H, W)   dparts: (N, C_k, H, W), null entries skipped;
// each overwritten, or added to when accumulate is set
template <typename T>
void ConcatBackward(const T* dout, int batch, std::size_t plane, const ConcatPart<T>* dparts, int count,
                    bool accumulate);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONCAT_H_
