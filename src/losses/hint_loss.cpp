#include "src/losses/hint_loss.h"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/losses/patch_matching_loss.h"
#include "src/losses/ssim_loss.h"
#include "src/losses/view_reconstruction_loss.h"

namespace zdepth {

namespace {

// a_v(x; e) of row y into a (W): the full-scale appearance terms the loss weights, per pixel.
void AppearanceRow(const StereoPyramid& pyramid, View view, const float* e, int y, const StereoLossOptions& options,
                   std::vector<float>* term, double* a) {
  const View other = view == View::kLeft ? View::kRight : View::kLeft;
  const int width = pyramid.width(0);
  const double ppu = static_cast<double>(width);
  for (int x = 0; x < width; ++x) a[x] = 0.0;
  auto add = [&](double w) {
    for (int x = 0; x < width; ++x) a[x] += w * (*term)[x];
  };
  if (const double w = TotalWeight(options, LossTerm::kPatchMatching); w != 0.0) {
    PatchMatchingRow(pyramid.grey(view, 0), pyramid.grey(other, 0), view, options.patch_sizes[0],
                     options.zncc_epsilon, e, ppu, y, term->data(), static_cast<double*>(nullptr));
    add(w);
  }
  if (const double w = TotalWeight(options, LossTerm::kViewReconstruction); w != 0.0) {
    ViewReconstructionRow(pyramid.colour(view, 0), pyramid.colour(other, 0), view, e, ppu, y, term->data(),
                          static_cast<double*>(nullptr));
    add(w);
  }
  if (const double w = TotalWeight(options, LossTerm::kSsim); w != 0.0 && TermComputed(options, LossTerm::kSsim)) {
    SsimRow(pyramid.colour(view, 0), pyramid.colour(other, 0), view, e, ppu, y, term->data(),
            static_cast<double*>(nullptr));
    add(w);
  }
}

// Row y of view v: m_v into mask_row, a_v(x; d) and a_v(x; h) into a_d, a_h (W).
void MaskRow(const StereoPyramid& pyramid, View view, const float* d, const float* h, int y,
             const StereoLossOptions& options, std::vector<float>* term, double* a_d, double* a_h,
             std::uint8_t* mask_row) {
  AppearanceRow(pyramid, view, d, y, options, term, a_d);
  AppearanceRow(pyramid, view, h, y, options, term, a_h);
  const int width = pyramid.width(0);
  const std::size_t row = static_cast<std::size_t>(y) * width;
  for (int x = 0; x < width; ++x) mask_row[x] = h[row + x] > 0.0f && a_h[x] < a_d[x] ? 1 : 0;
}

void CheckOptions(const StereoLossOptions& options) {
  const std::string invalid = ValidateStereoLossOptions(options);
  if (!invalid.empty()) throw std::invalid_argument("HintLoss: " + invalid);
}

}  // namespace

void HintMask(const StereoPyramid& pyramid, View view, const float* d, const float* h,
              const StereoLossOptions& options, std::uint8_t* mask, float* a_d, float* a_h) {
  CheckOptions(options);
  const int width = pyramid.width(0), height = pyramid.height(0);
#pragma omp parallel
  {
    std::vector<float> term(width);
    std::vector<double> row_d(width), row_h(width);
#pragma omp for schedule(dynamic, 2)
    for (int y = 0; y < height; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * width;
      MaskRow(pyramid, view, d, h, y, options, &term, row_d.data(), row_h.data(), mask + row);
      for (int x = 0; x < width; ++x) {
        if (a_d != nullptr) a_d[row + x] = static_cast<float>(row_d[x]);
        if (a_h != nullptr) a_h[row + x] = static_cast<float>(row_h[x]);
      }
    }
  }
}

HintLossReport HintLossForwardBackward(const StereoPyramid& pyramid, const float* disparity, const float* hint,
                                       const StereoLossOptions& options, double weight, float* grad, double scale,
                                       bool masked) {
  CheckOptions(options);
  if (!(weight >= 0.0) || !std::isfinite(weight))
    throw std::invalid_argument("HintLoss: the weight must be finite and >= 0, got " + std::to_string(weight));
  const int width = pyramid.width(0), height = pyramid.height(0);
  const std::size_t plane = static_cast<std::size_t>(width) * height;
  const double per_pixel = 1.0 / (2.0 * static_cast<double>(plane));
  // Per-row partial sums added in row order: the value does not depend on the thread count.
  std::vector<double> row_sum(2 * static_cast<std::size_t>(height), 0.0), row_hinted(row_sum);
#pragma omp parallel
  {
    std::vector<float> term(width);
    std::vector<double> a_d(width), a_h(width);
    std::vector<std::uint8_t> mask(width);
#pragma omp for schedule(dynamic, 2) collapse(2)
    for (int v = 0; v < 2; ++v) {
      for (int y = 0; y < height; ++y) {
        const float* d = disparity + v * plane;
        const float* h = hint + v * plane;
        const std::size_t row = static_cast<std::size_t>(y) * width;
        if (masked)
          MaskRow(pyramid, v == 0 ? View::kLeft : View::kRight, d, h, y, options, &term, a_d.data(), a_h.data(),
                  mask.data());
        else
          for (int x = 0; x < width; ++x) mask[x] = h[row + x] > 0.0f ? 1 : 0;
        for (int x = 0; x < width; ++x) {
          const std::size_t i = row + x;
          if (!mask[x]) continue;
          row_hinted[v * height + y] += 1.0;
          row_sum[v * height + y] += std::abs(static_cast<double>(d[i]) - h[i]);
          if (grad != nullptr && d[i] != h[i])
            grad[v * plane + i] += static_cast<float>((d[i] > h[i] ? 1.0 : -1.0) * scale * weight * per_pixel);
        }
      }
    }
  }
  double sum = 0.0, hinted = 0.0;
  for (std::size_t r = 0; r < row_sum.size(); ++r) sum += row_sum[r], hinted += row_hinted[r];
  return {weight * sum * per_pixel, hinted * per_pixel};
}

}  // namespace zdepth
