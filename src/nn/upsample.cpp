#include "src/nn/upsample.h"

#include <cstdint>

#include "src/nn/backward_fault.h"

namespace zdepth::nn {

template <typename T>
void Upsample2xForward(const T* in, T* out, std::size_t planes, int height, int width) {
  const std::int64_t rows = static_cast<std::int64_t>(planes) * height;
#pragma omp parallel for schedule(static) if (rows * width > 8192)
  for (std::int64_t r = 0; r < rows; ++r) {
    const T* src = in + r * width;
    T* dst0 = out + 4 * r * width;
    T* dst1 = dst0 + 2 * width;
    for (int x = 0; x < width; ++x) dst0[2 * x] = dst0[2 * x + 1] = src[x];
    for (int x = 0; x < 2 * width; ++x) dst1[x] = dst0[x];
  }
}

template <typename T>
void Upsample2xBackward(const T* dout, T* din, std::size_t planes, int height, int width, bool accumulate) {
  const std::int64_t rows = static_cast<std::int64_t>(planes) * height;
#pragma omp parallel for schedule(static) if (rows * width > 8192)
  for (std::int64_t r = 0; r < rows; ++r) {
    const T* g0 = dout + 4 * r * width;
    const T* g1 = g0 + 2 * width;
    T* dst = din + r * width;
    for (int x = 0; x < width; ++x) {
      const T sum = (g0[2 * x] + g0[2 * x + 1]) + (g1[2 * x] + g1[2 * x + 1]);
      dst[x] = accumulate ? dst[x] + sum : sum;
    }
  }
  ApplyBackwardFault(BackwardFault::kUpsample, din, planes * static_cast<std::size_t>(height) * width);
}

template void Upsample2xForward<float>(const float*, float*, std::size_t, int, int);
template void Upsample2xForward<double>(const double*, double*, std::size_t, int, int);
template void Upsample2xBackward<float>(const float*, float*, std::size_t, int, int, bool);
template void Upsample2xBackward<double>(const double*, double*, std::size_t, int, int, bool);

}  // namespace zdepth::nn
