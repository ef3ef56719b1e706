#include "src/losses/paper_loss.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace zdepth {

std::string LossTermName(LossTerm term) {
  switch (term) {
    case LossTerm::kPatchMatching: return "pm";
    case LossTerm::kViewReconstruction: return "vr";
    case LossTerm::kSmoothness: return "ds";
    case LossTerm::kConsistency: return "dc";
    case LossTerm::kSsim: return "ssim";
    case LossTerm::kNone: break;
  }
  return "none";
}

bool ParseLossTerm(const std::string& name, LossTerm* term) {
  for (LossTerm t : {LossTerm::kNone, LossTerm::kPatchMatching, LossTerm::kViewReconstruction,
                     LossTerm::kSmoothness, LossTerm::kConsistency, LossTerm::kSsim}) {
    if (LossTermName(t) == name) {
      *term = t;
      return true;
    }
  }
  return false;
}

double LossWeights::of(LossTerm term) const {
  switch (term) {
    case LossTerm::kPatchMatching: return pm;
    case LossTerm::kViewReconstruction: return vr;
    case LossTerm::kSmoothness: return ds;
    case LossTerm::kConsistency: return dc;
    case LossTerm::kSsim:  // not a term of Eq. 2
    case LossTerm::kNone: break;
  }
  return 0.0;
}

double TermUnitFactor(LossTerm term, int width) {
  const bool disparity_valued = term == LossTerm::kSmoothness || term == LossTerm::kConsistency;
  return disparity_valued ? 1.0 / static_cast<double>(width) : 1.0;
}

double TermPixelCount(LossTerm term, int width, int height) {
  if (term == LossTerm::kSsim) return static_cast<double>(width - 2) * (height - 2);
  return static_cast<double>(width) * height;
}

double TotalWeight(const StereoLossOptions& options, LossTerm term) {
  if (options.appearance == AppearanceLoss::kZnccL1) return options.weights.of(term);
  switch (term) {
    case LossTerm::kSsim: return options.ssim_alpha;
    case LossTerm::kViewReconstruction: return 1.0 - options.ssim_alpha;
    case LossTerm::kPatchMatching: return 0.0;
    default: return options.weights.of(term);
  }
}

bool TermComputed(const StereoLossOptions& options, LossTerm term) {
  return term != LossTerm::kSsim || options.appearance == AppearanceLoss::kSsimL1;
}

std::string ValidateStereoLossOptions(const StereoLossOptions& options) {
  const std::pair<const char*, double> weights[] = {{"w_p (patch matching)", options.weights.pm},
                                                    {"w_v (view reconstruction)", options.weights.vr},
                                                    {"w_d (smoothness)", options.weights.ds},
                                                    {"w_c (consistency)", options.weights.dc}};
  std::ostringstream message;
  for (const auto& [name, w] : weights) {
    if (!std::isfinite(w) || w < 0.0) {
      message << "loss weight " << name << " must be finite and >= 0, got " << w;
      return message.str();
    }
  }
  for (int s = 0; s < kLossScales; ++s) {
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
  if (!std::isfinite(options.ssim_alpha) || options.ssim_alpha < 0.0 || options.ssim_alpha > 1.0) {
    message << "SSIM alpha must be in [0, 1], got " << options.ssim_alpha;
    return message.str();
  }
  if (options.appearance != AppearanceLoss::kZnccL1 && options.appearance != AppearanceLoss::kSsimL1) {
    return "unknown appearance loss";
  }
  return "";
}

double WeightedTotal(const LossWeights& w, double pm, double vr, double ds, double dc) {
  return w.pm * pm + w.vr * vr + w.ds * ds + w.dc * dc;
}

namespace {

// Not inlined: products shared with Eq. 2's total would change how the compiler fuses
// that total's multiply-adds, and so its last bit, against the paper's path as it was
// before this variant existed.
[[gnu::noinline]] double SsimL1Total(const StereoLossOptions& options, const LossTerms& terms) {
  return TotalWeight(options, LossTerm::kSsim) * terms.ssim +
         TotalWeight(options, LossTerm::kViewReconstruction) * terms.vr + options.weights.ds * terms.ds +
         options.weights.dc * terms.dc;
}

}  // namespace

LossTerms CombineScaleViewMeans(const ScaleViewMeans& means, const StereoLossOptions& options) {
  LossTerms terms;
  for (int s = 0; s < kLossScales; ++s) {
    ScaleLossTerms& out = terms.per_scale[s];
    double* scale_terms[kLossTermCount] = {&out.pm, &out.vr, &out.ds, &out.dc, &out.ssim};
    double* mean_terms[kLossTermCount] = {&terms.pm, &terms.vr, &terms.ds, &terms.dc, &terms.ssim};
    for (int t = 0; t < kLossTermCount; ++t) {
      const double sum_views = means[s][t][0] + means[s][t][1];
      *scale_terms[t] = sum_views / kLossViews;
      *mean_terms[t] += kScaleViewMean * sum_views;
    }
  }
  terms.total = options.appearance == AppearanceLoss::kSsimL1
                    ? SsimL1Total(options, terms)
                    : WeightedTotal(options.weights, terms.pm, terms.vr, terms.ds, terms.dc);
  return terms;
}

}  // namespace zdepth
