#include "src/losses/stereo_loss.h"

#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>

namespace zdepth {

namespace {

constexpr double kViewsAndScales = 2.0 * kPyramidLevels;  // the means of the multi-scale total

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

}  // namespace

std::string LossTermName(LossTerm term) {
  switch (term) {
    case LossTerm::kPatchMatching: return "pm";
    case LossTerm::kViewReconstruction: return "vr";
    case LossTerm::kSmoothness: return "ds";
    case LossTerm::kConsistency: return "dc";
    case LossTerm::kNone: break;
  }
  return "none";
}

bool ParseLossTerm(const std::string& name, LossTerm* term) {
  for (LossTerm t : {LossTerm::kNone, LossTerm::kPatchMatching, LossTerm::kViewReconstruction,
                     LossTerm::kSmoothness, LossTerm::kConsistency}) {
    if (LossTermName(t) == name) {
      *term = t;
      return true;
    }
  }
  return false;
}

std::string ValidateStereoLossOptions(const StereoLossOptions& options) {
  const std::pair<const char*, double> weights[] = {{"w_p (patch matching)", options.weight_pm},
                                                    {"w_v (view reconstruction)", options.weight_vr},
                                                    {"w_d (smoothness)", options.weight_ds},
                                                    {"w_c (consistency)", options.weight_dc}};
  std::ostringstream message;
  for (const auto& [name, w] : weights) {
    if (!std::isfinite(w) || w < 0.0) {
      message << "loss weight " << name << " must be finite and >= 0, got " << w;
      return message.str();
    }
  }
  for (int s = 0; s < kPyramidLevels; ++s) {
    const int n = options.patch_sizes[s];
    if (n < 1 || n % 2 == 0 || n > kMaxPatchSize) {
      message << "patch size of scale " << s << " must be odd in 1.." << kMaxPatchSize << ", got " << n;
      return message.str();
    }
  }
  if (!std::isfinite(options.zncc_epsilon) || options.zncc_epsilon <= 0.0) {
    message << "ZNCC epsilon must be finite and > 0, got " << options.zncc_epsilon;
    return message.str();
  }
  return "";
}

template <typename T>
LossTerms StereoLossForwardBackward(const StereoPyramid& pyramid,
                                    const std::array<const T*, kPyramidLevels>& disparity,
                                    const std::array<T*, kPyramidLevels>& grad, double scale,
                                    const StereoLossOptions& options, T* lpm_left_full,
                                    StereoLossWorkspace* workspace) {
  const std::string invalid = ValidateStereoLossOptions(options);
  if (!invalid.empty()) throw std::invalid_argument("StereoLoss: " + invalid);
  thread_local StereoLossWorkspace own_workspace;
  StereoLossWorkspace& ws = workspace != nullptr ? *workspace : own_workspace;

  LossTerms terms;
  for (int s = 0; s < kPyramidLevels; ++s) {
    const StereoScale& level = pyramid.scales[s];
    const int width = level.width(), height = level.height();
    const std::size_t plane = static_cast<std::size_t>(width) * height;
    CheckFinite(disparity[s], s, width, height);
    const double pixels_per_unit = width;  // d = fraction * W_s
    const bool backward = grad[s] != nullptr;
    ScaleLossTerms& out = terms.per_scale[s];

    // Forward: [view] left = 0, right = 1; channel v of disparity[s] is view v.
    for (int v = 0; v < 2; ++v) {
      const View view = v == 0 ? View::kLeft : View::kRight;
      const View other = v == 0 ? View::kRight : View::kLeft;
      const T* d = disparity[s] + v * plane;
      const T* d_other = disparity[s] + (1 - v) * plane;
      StereoLossWorkspace::View2& cache = ws.caches[s][v];
      T* lpm_map = (s == 0 && view == View::kLeft) ? lpm_left_full : nullptr;
      out.pm += 0.5 * PatchMatchingForward(level.grey(view), level.grey(other), view,
                                           options.patch_sizes[s], options.zncc_epsilon, d,
                                           pixels_per_unit, lpm_map, backward ? &cache.pm : nullptr);
      out.vr += 0.5 * ViewReconstructionForward(level.colour(view), level.colour(other), view, d,
                                                pixels_per_unit, static_cast<T*>(nullptr),
                                                backward ? &cache.vr : nullptr);
      out.ds += 0.5 * DisparitySmoothnessForward(level.edges(view), d, pixels_per_unit,
                                                 static_cast<T*>(nullptr), backward ? &cache.ds : nullptr);
      out.dc += 0.5 * LrConsistencyForward(view, width, height, d, d_other, pixels_per_unit,
                                           static_cast<T*>(nullptr), backward ? &cache.dc : nullptr);
    }
    terms.pm += out.pm / kPyramidLevels;
    terms.vr += out.vr / kPyramidLevels;
    terms.ds += out.ds / kPyramidLevels;
    terms.dc += out.dc / kPyramidLevels;

    if (!backward) continue;
    // Backward: each (scale, view) mean enters L_total with weight w / (2 * 4).
    const double base = scale / kViewsAndScales;
    for (int v = 0; v < 2; ++v) {
      T* g = grad[s] + v * plane;
      T* g_other = grad[s] + (1 - v) * plane;
      const StereoLossWorkspace::View2& cache = ws.caches[s][v];
      PatchMatchingBackward(cache.pm, base * options.weight_pm * Sign(options, LossTerm::kPatchMatching), g);
      ViewReconstructionBackward(cache.vr, base * options.weight_vr * Sign(options, LossTerm::kViewReconstruction), g);
      DisparitySmoothnessBackward(cache.ds, base * options.weight_ds * Sign(options, LossTerm::kSmoothness), g);
      LrConsistencyBackward(cache.dc, base * options.weight_dc * Sign(options, LossTerm::kConsistency), g, g_other);
    }
  }
  terms.total = options.weight_pm * terms.pm + options.weight_vr * terms.vr +
                options.weight_ds * terms.ds + options.weight_dc * terms.dc;
  return terms;
}

template LossTerms StereoLossForwardBackward<float>(const StereoPyramid&,
                                                    const std::array<const float*, kPyramidLevels>&,
                                                    const std::array<float*, kPyramidLevels>&, double,
                                                    const StereoLossOptions&, float*, StereoLossWorkspace*);
template LossTerms StereoLossForwardBackward<double>(const StereoPyramid&,
                                                     const std::array<const double*, kPyramidLevels>&,
                                                     const std::array<double*, kPyramidLevels>&, double,
                                                     const StereoLossOptions&, double*, StereoLossWorkspace*);

}  // namespace zdepth
