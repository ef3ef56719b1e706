#include "src/losses/view_reconstruction_loss.h"

#include <cstddef>
#include <stdexcept>

#include "src/image/warp_error.h"
#include "src/losses/row_reduction.h"

namespace zdepth {

namespace {
constexpr int kMaxChannels = 4;
}  // namespace

template <typename T>
double ViewReconstructionForward(const Image& target, const Image& source, View view,
                                 const T* disparity, double pixels_per_unit, T* loss_map,
                                 ViewReconstructionCache* cache) {
  const int width = target.width, height = target.height, channels = target.channels;
  if (source.width != width || source.height != height || source.channels != channels ||
      channels < 1 || channels > kMaxChannels) {
    throw std::invalid_argument("ViewReconstructionForward: needs two images of one size, 1-4 channels");
  }
  const double direction = SampleDirection(view);
  std::vector<double>* row_sums = ScratchRowSums();
  double* dloss_dd = nullptr;
  if (cache != nullptr) {
    dloss_dd = cache->Prepare(target.plane_size(), pixels_per_unit);
    row_sums = &cache->row_sums;
  }
  const double sum = ParallelRowSum(height, row_sums, [&](int y) {
    double pixel[kMaxChannels];
    double row_sum = 0.0;
    for (int x = 0; x < width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * width + x;
      for (int c = 0; c < channels; ++c) pixel[c] = target.row(c, y)[x];
      const double source_x = static_cast<double>(x) + direction * (static_cast<double>(disparity[k]) * pixels_per_unit);
      const WarpErrorAndSlope e = WarpAbsErrorWithSlope(source, pixel, y, source_x);
      row_sum += e.error;
      if (loss_map != nullptr) loss_map[k] = static_cast<T>(e.error);
      if (dloss_dd != nullptr) dloss_dd[k] = direction * e.slope;
    }
    return row_sum;
  });
  return sum / static_cast<double>(target.plane_size());
}

#define ZDEPTH_INSTANTIATE(T)                                                                 \
  template double ViewReconstructionForward<T>(const Image&, const Image&, View, const T*,    \
                                               double, T*, ViewReconstructionCache*);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth
