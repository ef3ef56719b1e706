#include "src/nn/concat.h"

#include <cstring>

#include "src/nn/backward_fault.h"

namespace zdepth::nn {

namespace {
template <typename P>
int TotalChannels(const P* parts, int count) {
  int total = 0;
  for (int k = 0; k < count; ++k) total += parts[k].channels;
  return total;
}
}  // namespace

// Channel offset of part k in the concatenation.
template <typename P>
int ChannelOffset(const P* parts, int k) {
  int offset = 0;
  for (int i = 0; i < k; ++i) offset += parts[i].channels;
  return offset;
}

template <typename T>
void ConcatForward(const ConcatPart<const T>* parts, int count, int batch, std::size_t plane, T* out) {
  const int total = TotalChannels(parts, count);
  // One (image, part) copy per iteration; the copies are large (decoder planes).
#pragma omp parallel for collapse(2) schedule(static) if (static_cast<std::size_t>(batch) * total * plane > 65536)
  for (int n = 0; n < batch; ++n)
    for (int k = 0; k < count; ++k) {
      const std::size_t len = static_cast<std::size_t>(parts[k].channels) * plane;
      T* dst = out + (static_cast<std::size_t>(n) * total + ChannelOffset(parts, k)) * plane;
      std::memcpy(dst, parts[k].data + n * len, len * sizeof(T));
    }
}

template <typename T>
void ConcatBackward(const T* dout, int batch, std::size_t plane, const ConcatPart<T>* dparts, int count,
                    bool accumulate) {
  const int total = TotalChannels(dparts, count);
#pragma omp parallel for collapse(2) schedule(static) if (static_cast<std::size_t>(batch) * total * plane > 65536)
  for (int n = 0; n < batch; ++n)
    for (int k = 0; k < count; ++k) {
      const auto& p = dparts[k];
      if (p.data == nullptr) continue;
      const std::size_t len = static_cast<std::size_t>(p.channels) * plane;
      const T* src = dout + (static_cast<std::size_t>(n) * total + ChannelOffset(dparts, k)) * plane;
      T* dst = p.data + n * len;
      if (accumulate) {
        for (std::size_t i = 0; i < len; ++i) dst[i] += src[i];
      } else {
        std::memcpy(dst, src, len * sizeof(T));
      }
    }
  for (int k = 0; k < count; ++k)
    ApplyBackwardFault(BackwardFault::kConcat, dparts[k].data, static_cast<std::size_t>(batch) * dparts[k].channels * plane);
}

template void ConcatForward<float>(const ConcatPart<const float>*, int, int, std::size_t, float*);
template void ConcatForward<double>(const ConcatPart<const double>*, int, int, std::size_t, double*);
template void ConcatBackward<float>(const float*, int, std::size_t, const ConcatPart<float>*, int, bool);
template void ConcatBackward<double>(const double*, int, std::size_t, const ConcatPart<double>*, int, bool);

}  // namespace zdepth::nn
