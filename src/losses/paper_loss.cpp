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

double LossWeights::of(LossTerm term) const {
  switch (term) {
    case LossTerm::kPatchMatching: return pm;
    case LossTerm::kViewReconstruction: return vr;
    case LossTerm::kSmoothness: return ds;
    case LossTerm::kConsistency: return dc;
    case LossTerm::kNone: break;
  }
  return 0.0;
}

double TermUnitFactor(LossTerm term, int width) {
  const bool disparity_valued = term == LossTerm::kSmoothness || term == LossTerm::kConsistency;
  return disparity_valued ? 1.0 / static_cast<double>(width) : 1.0;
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
  return "";
}

double WeightedTotal(const LossWeights& w, double pm, double vr, double ds, double dc) {
  return w.pm * pm + w.vr * vr + w.ds * ds + w.dc * dc;
}

LossTerms CombineScaleViewMeans(const std::array<std::array<std::array<double, kLossViews>, 4>, kLossScales>& means,
                                const LossWeights& weights) {
  LossTerms terms;
  for (int s = 0; s < kLossScales; ++s) {
    ScaleLossTerms& out = terms.per_scale[s];
    double* scale_terms[4] = {&out.pm, &out.vr, &out.ds, &out.dc};
    double* mean_terms[4] = {&terms.pm, &terms.vr, &terms.ds, &terms.dc};
    for (int t = 0; t < 4; ++t) {
      const double sum_views = means[s][t][0] + means[s][t][1];
      *scale_terms[t] = sum_views / kLossViews;
      *mean_terms[t] += kScaleViewMean * sum_views;
    }
  }
  terms.total = WeightedTotal(weights, terms.pm, terms.vr, terms.ds, terms.dc);
  return terms;
}

}  // namespace zdepth
