#include "src/losses/view_reconstruction_loss.h"

#include <cstddef>
#include <stdexcept>

#include "src/image/warp_error.h"

namespace zdepth {

namespace {
constexpr int kMaxChannels = 4;  // WarpAbsErrorWithSlope reads one target pixel of these
}  // namespace

template <typename T>
double ViewReconstructionRow(const Image& target, const Image& source, View view, const T* disparity,
                             double pixels_per_unit, int y, T* loss_row, double* dloss_dd_row) {
  const int width = target.width, channels = target.channels;
  const double direction = SampleDirection(view);
  double pixel[kMaxChannels];
  double row_sum = 0.0;
  for (int x = 0; x < width; ++x) {
    const std::size_t k = static_cast<std::size_t>(y) * width + x;
    for (int c = 0; c < channels; ++c) pixel[c] = target.row(c, y)[x];
    const double source_x =
        static_cast<double>(x) + direction * (static_cast<double>(disparity[k]) * pixels_per_unit);
    const WarpErrorAndSlope e = WarpAbsErrorWithSlope(source, pixel, y, source_x);
    row_sum += e.error;
    if (loss_row != nullptr) loss_row[x] = static_cast<T>(e.error);
    if (dloss_dd_row != nullptr) dloss_dd_row[x] = direction * e.slope;
  }
  return row_sum;
}

template <typename T>
double ViewReconstructionForward(const Image& target, const Image& source, View view,
                                 const T* disparity, double pixels_per_unit, T* loss_map,
                                 ViewReconstructionCache* cache) {
  if (source.width != target.width || source.height != target.height ||
      source.channels != target.channels || target.channels < 1 || target.channels > kMaxChannels ||
      target.width < 2) {
    throw std::invalid_argument(
        "ViewReconstructionForward: needs two images of one size, width >= 2, 1-4 channels");
  }
  return PixelwiseForward(target.width, target.height, pixels_per_unit, loss_map, cache,
                          [&](int y, T* loss_row, double* dloss_dd_row) {
                            return ViewReconstructionRow(target, source, view, disparity, pixels_per_unit,
                                                         y, loss_row, dloss_dd_row);
                          });
}

#define ZDEPTH_INSTANTIATE(T)                                                                 \
  template double ViewReconstructionForward<T>(const Image&, const Image&, View, const T*,    \
                                               double, T*, ViewReconstructionCache*);         \
  template double ViewReconstructionRow<T>(const Image&, const Image&, View, const T*, double, int, \
                                           T*, double*);
ZDEPTH_INSTANTIATE(float)
ZDEPTH_INSTANTIATE(double)
#undef ZDEPTH_INSTANTIATE

}  // namespace zdepth
