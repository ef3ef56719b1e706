#include "src/nn/concat.h"

#include <cstring>

namespace zdepth::nn {

namespace {
template <typename P>
int TotalChannels(const P* parts, int count) {
  int total = 0;
  for (int k = 0; k < count; ++k) total += parts[k].channels;
  return total;
}
}  // namespace

template <typename T>
void ConcatForward(const ConcatPart<const T>* parts, int count, int batch, std::size_t plane, T* out) {
  const int total = TotalChannels(parts, count);
  for (int n = 0; n < batch; ++n) {
    T* dst = out + static_cast<std::size_t>(n) * total * plane;
    for (int k = 0; k < count; ++k) {
      const auto& p = parts[k];
      const std::size_t len = static_cast<std::size_t>(p.channels) * plane;
      std::memcpy(dst, p.data + n * len, len * sizeof(T));
      dst += len;
    }
  }
}

template <typename T>
void ConcatBackward(const T* dout, int batch, std::size_t plane, const ConcatPart<T>* dparts, int count,
                    bool accumulate) {
  const int total = TotalChannels(dparts, count);
  for (int n = 0; n < batch; ++n) {
    const T* src = dout + static_cast<std::size_t>(n) * total * plane;
    for (int k = 0; k < count; ++k) {
      const auto& p = dparts[k];
      const std::size_t len = static_cast<std::size_t>(p.channels) * plane;
      if (p.data != nullptr) {
        T* dst = p.data + n * len;
        if (accumulate) {
          for (std::size_t i = 0; i < len; ++i) dst[i] += src[i];
        } else {
          std::memcpy(dst, src, len * sizeof(T));
        }
      }
      src += len;
    }
  }
}

template void ConcatForward<float>(const ConcatPart<const float>*, int, int, std::size_t, float*);
template void ConcatForward<double>(const ConcatPart<const double>*, int, int, std::size_t, double*);
template void ConcatBackward<float>(const float*, int, std::size_t, const ConcatPart<float>*, int, bool);
template void ConcatBackward<double>(const double*, int, std::size_t, const ConcatPart<double>*, int, bool);

}  // namespace zdepth::nn
