#include "src/losses/stereo_loss.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace zdepth {

namespace {

// A non-finite disparity (a diverged network) would reach the sampler's integer taps;
// report where instead.
template <typename T>
void CheckFinite(const T* disparity, int scale, int width, int height) {
  const std::size_t plane = static_cast<std::size_t>(width) * height;
  for (std::size_t k = 0; k < 2 * plane; ++k) {
    if (!std::isfinite(static_cast<double>(disparity[k]))) {
      std::ostringstream message;
      message << "StereoLoss: non-finite disparity " << static_cast<double>(disparity[k]) << " at scale "
              << scale << ", " << (k < plane ? "left" : "right") << " view, pixel ("
              << (k % plane) % width << ", " << (k % plane) / width << ")";
      throw std::invalid_argument(message.str());
    }
  }
}

double Sign(const StereoLossOptions& options, LossTerm term) {
  return options.flipped_backward == term ? -1.0 : 1.0;
}

// The per-row scratch of one thread: the local derivatives of L_PM and L_VR and the
// L_DC cache entries of the row being finished (sized to the widest row, reused).
struct RowScratch {
  std::vector<double> pm, vr, ssim;
  std::vector<LrConsistencyCache::Pixel> dc;
  void Reserve(int width) {
    if (static_cast<int>(pm.size()) >= width) return;
    pm.resize(width);
    vr.resize(width);
    ssim.resize(width);
    dc.resize(width);
  }
};

constexpr int kSsimTerm = 4;  // index of LossTerm::kSsim in kLossTerms

// A row of per-pixel values of type T for the weighted terms (one per thread and slot).
template <typename T>
T* RowValues(int slot, int width) {
  thread_local std::array<std::vector<T>, 2> rows;
  if (static_cast<int>(rows[slot].size()) < width) rows[slot].resize(width);
  return rows[slot].data();
}

template <typename T>
double WeightedRowSum(const float* weight, const T* values, int width) {
  double sum = 0.0;
  for (int x = 0; x < width; ++x) sum += static_cast<double>(weight[x]) * static_cast<double>(values[x]);
  return sum;
}

// Row y of scale s, both views, every term: the row sums into sums[term * 2 + view] and,
// if grad is non-null, the row's gradient (L_SSIM's: its window coefficients into
// ssim_coefficients[view], gathered by SsimGradientRow). factor[t]: d L_total / d (the
// row sum of term t of one view at this scale, in the layer's pixel values) times
// pixels_per_unit, the chain rule from the layers' pixel derivatives to the fractions.
template <typename T>
void FinishRow(const StereoPyramid& pyramid, int s, int y, const T* disparity, T* grad,
               const StereoLossOptions& options, const std::array<double, kLossTermCount>& factor,
               double pixels_per_unit, T* lpm_left_full, RowScratch* scratch, double* sums,
               const std::array<double*, kLossViews>& ssim_coefficients, const float* left_weight) {
  const int width = pyramid.width(s);
  const std::size_t plane = pyramid.left[s].plane_size(), row = static_cast<std::size_t>(y) * width;
  const bool backward = grad != nullptr;
  for (int v = 0; v < 2; ++v) {
    const View view = v == 0 ? View::kLeft : View::kRight;
    const View other = v == 0 ? View::kRight : View::kLeft;
    const T* d = disparity + v * plane;
    const T* d_other = disparity + (1 - v) * plane;
    T* lpm_row = (s == 0 && view == View::kLeft && lpm_left_full != nullptr) ? lpm_left_full + row : nullptr;
    const float* weight = (s == 0 && view == View::kLeft && left_weight != nullptr) ? left_weight + row : nullptr;
    if (weight != nullptr && lpm_row == nullptr) lpm_row = RowValues<T>(0, width);
    T* lvr_row = weight != nullptr ? RowValues<T>(1, width) : nullptr;
    sums[0 * 2 + v] = PatchMatchingRow(pyramid.grey(view, s), pyramid.grey(other, s), view, options.patch_sizes[s],
                                       options.zncc_epsilon, d, pixels_per_unit, y, lpm_row,
                                       backward ? scratch->pm.data() : nullptr);
    sums[1 * 2 + v] = ViewReconstructionRow(pyramid.colour(view, s), pyramid.colour(other, s), view, d,
                                            pixels_per_unit, y, lvr_row, backward ? scratch->vr.data() : nullptr);
    if (weight != nullptr) {
      // Each pixel's l_PM and l_VR depend on its own disparity only (the fronto-parallel
      // patch and the sample at x -+ d), so omega scales its value and its derivative.
      sums[0 * 2 + v] = WeightedRowSum(weight, lpm_row, width);
      sums[1 * 2 + v] = WeightedRowSum(weight, lvr_row, width);
      if (backward)
        for (int x = 0; x < width; ++x) scratch->pm[x] *= weight[x], scratch->vr[x] *= weight[x];
    }
    sums[2 * 2 + v] = DisparitySmoothnessRow(pyramid.edges(view, s), d, pixels_per_unit, y, static_cast<T*>(nullptr));
    sums[3 * 2 + v] = LrConsistencyRow(view, width, d, d_other, pixels_per_unit, y, static_cast<T*>(nullptr),
                                       backward ? scratch->dc.data() : nullptr);
    sums[kSsimTerm * 2 + v] = 0.0;
    if (TermComputed(options, LossTerm::kSsim)) {
      const Image& target = pyramid.colour(view, s);
      sums[kSsimTerm * 2 + v] =
          SsimRow(target, pyramid.colour(other, s), view, d, pixels_per_unit, y, static_cast<T*>(nullptr),
                  backward ? ssim_coefficients[v] + y * SsimCoefficientRow(target) : nullptr);
    }
    if (!backward) continue;
    T* g = grad + v * plane;
    T* g_row = g + row;
    for (int x = 0; x < width; ++x) {
      g_row[x] += static_cast<T>(factor[0] * scratch->pm[x] + factor[1] * scratch->vr[x]);
    }
    DisparitySmoothnessBackwardRow(pyramid.edges(view, s), d, pixels_per_unit, y, factor[2], g);
    LrConsistencyBackwardRow(scratch->dc.data(), width, y, factor[3], g, grad + (1 - v) * plane);
  }
}

// L_SSIM's gradient of row y of scale s, both views, from the window coefficients of
// every row (FinishRow's).
template <typename T>
void SsimGradientRow(const StereoPyramid& pyramid, int s, int y, const T* disparity, T* grad, double factor,
                     double pixels_per_unit, const std::array<double*, kLossViews>& ssim_coefficients,
                     RowScratch* scratch) {
  const int width = pyramid.width(s);
  const std::size_t plane = pyramid.left[s].plane_size(), row = static_cast<std::size_t>(y) * width;
  for (int v = 0; v < 2; ++v) {
    const View view = v == 0 ? View::kLeft : View::kRight;
    const View other = v == 0 ? View::kRight : View::kLeft;
    SsimGatherRow(pyramid.colour(view, s), pyramid.colour(other, s), view, disparity + v * plane,
                  pixels_per_unit, y, ssim_coefficients[v], scratch->ssim.data());
    T* g_row = grad + v * plane + row;
    for (int x = 0; x < width; ++x) g_row[x] += static_cast<T>(factor * scratch->ssim[x]);
  }
}

}  // namespace

template <typename T>
LossTerms StereoLossForwardBackward(const StereoPyramid& pyramid,
                                    const std::array<const T*, kPyramidLevels>& disparity,
                                    const std::array<T*, kPyramidLevels>& grad, double scale,
                                    const StereoLossOptions& options, T* lpm_left_full,
                                    StereoLossWorkspace* workspace, const float* left_weight) {
  const std::string invalid = ValidateStereoLossOptions(options);
  if (!invalid.empty()) throw std::invalid_argument("StereoLoss: " + invalid);
  thread_local StereoLossWorkspace own_workspace;
  StereoLossWorkspace& ws = workspace != nullptr ? *workspace : own_workspace;

  // Rows of all scales in one index: row_start[s] .. row_start[s + 1].
  std::array<int, kPyramidLevels + 1> row_start{};
  std::array<std::array<double, kLossTermCount>, kPyramidLevels> factor{};
  const bool ssim = TermComputed(options, LossTerm::kSsim);
  const bool backward = grad[0] != nullptr;
  if (pyramid.levels() != kPyramidLevels) throw std::invalid_argument("StereoLoss: the pyramid needs 4 levels");
  for (int s = 0; s < kPyramidLevels; ++s) {
    const int width = pyramid.width(s), height = pyramid.height(s);
    if (width < 2 || pyramid.right[s].width != width || pyramid.right[s].height != height) {
      throw std::invalid_argument("StereoLoss: pyramid scale " + std::to_string(s) + " is malformed");
    }
    if (ssim && (width < 3 || height < 3)) {
      throw std::invalid_argument("StereoLoss: pyramid scale " + std::to_string(s) + " is " +
                                  std::to_string(width) + "x" + std::to_string(height) +
                                  "; the SSIM appearance loss needs at least 3x3");
    }
    CheckFinite(disparity[s], s, width, height);
    row_start[s + 1] = row_start[s] + height;
    for (int t = 0; t < kLossTermCount; ++t) {
      const LossTerm term = kLossTerms[t];
      const double per_row_sum = scale * kScaleViewMean / TermPixelCount(term, width, height);
      factor[s][t] = TotalWeight(options, term) * Sign(options, term) * per_row_sum *
                     TermUnitFactor(term, width) * width;
    }
  }
  const int rows = row_start[kPyramidLevels];
  ws.row_sums.resize(rows);
  std::array<std::array<double*, kLossViews>, kPyramidLevels> ssim_coefficients{};
  if (ssim && backward) {
    for (int s = 0; s < kPyramidLevels; ++s) {
      for (int v = 0; v < kLossViews; ++v) {
        std::vector<double>& c = ws.ssim_coefficients[s][v];
        c.resize(SsimCoefficientRow(pyramid.left[s]) * pyramid.height(s));
        ssim_coefficients[s][v] = c.data();
      }
    }
  }

#pragma omp parallel
  {
    thread_local RowScratch scratch;
    scratch.Reserve(pyramid.width(0));
#pragma omp for schedule(dynamic, 2)
    for (int r = 0; r < rows; ++r) {
      int s = 0;
      while (r >= row_start[s + 1]) ++s;
      FinishRow(pyramid, s, r - row_start[s], disparity[s], grad[s], options, factor[s],
                static_cast<double>(pyramid.width(s)), lpm_left_full, &scratch, ws.row_sums[r].data(),
                ssim_coefficients[s], left_weight);
    }
    // The implicit barrier above: every row's SSIM window coefficients are stored.
    if (ssim && backward) {
#pragma omp for schedule(dynamic, 2)
      for (int r = 0; r < rows; ++r) {
        int s = 0;
        while (r >= row_start[s + 1]) ++s;
        SsimGradientRow(pyramid, s, r - row_start[s], disparity[s], grad[s], factor[s][kSsimTerm],
                        static_cast<double>(pyramid.width(s)), ssim_coefficients[s], &scratch);
      }
    }
  }

  ScaleViewMeans means{};
  for (int s = 0; s < kPyramidLevels; ++s) {
    std::array<double, 2 * kLossTermCount> sum{};
    for (int r = row_start[s]; r < row_start[s + 1]; ++r)
      for (int i = 0; i < 2 * kLossTermCount; ++i) sum[i] += ws.row_sums[r][i];
    for (int t = 0; t < kLossTermCount; ++t) {
      const double pixels = TermPixelCount(kLossTerms[t], pyramid.width(s), pyramid.height(s));
      for (int v = 0; v < kLossViews; ++v)
        means[s][t][v] = sum[t * 2 + v] * TermUnitFactor(kLossTerms[t], pyramid.width(s)) / pixels;
    }
  }
  return CombineScaleViewMeans(means, options);
}

template LossTerms StereoLossForwardBackward<float>(const StereoPyramid&,
                                                    const std::array<const float*, kPyramidLevels>&,
                                                    const std::array<float*, kPyramidLevels>&, double,
                                                    const StereoLossOptions&, float*, StereoLossWorkspace*,
                                                    const float*);
template LossTerms StereoLossForwardBackward<double>(const StereoPyramid&,
                                                     const std::array<const double*, kPyramidLevels>&,
                                                     const std::array<double*, kPyramidLevels>&, double,
                                                     const StereoLossOptions&, double*, StereoLossWorkspace*,
                                                     const float*);

}  // namespace zdepth
