#include "src/eval/depth_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace zdepth {

DepthErrors ComputeDepthErrors(const std::vector<double>& gt, const std::vector<double>& pred) {
  if (gt.size() != pred.size()) {
    throw std::invalid_argument("ComputeDepthErrors: " + std::to_string(gt.size()) + " GT values but " +
                                std::to_string(pred.size()) + " predictions");
  }
  if (gt.empty()) throw std::invalid_argument("ComputeDepthErrors: no pixel to evaluate (empty mask)");
  double abs_rel = 0.0, sq_rel = 0.0, sq = 0.0, log_sq = 0.0;
  std::size_t within[3] = {0, 0, 0};
  const double thresholds[3] = {1.25, 1.25 * 1.25, 1.25 * 1.25 * 1.25};
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const double g = gt[i], p = pred[i];
    if (!(std::isfinite(g) && g > 0.0 && std::isfinite(p) && p > 0.0)) {
      throw std::invalid_argument("ComputeDepthErrors: pixel " + std::to_string(i) + " has GT " +
                                  std::to_string(g) + " and prediction " + std::to_string(p) +
                                  "; both must be finite and > 0");
    }
    const double e = g - p;
    abs_rel += std::abs(e) / g;
    sq_rel += e * e / g;
    sq += e * e;
    const double log_e = std::log(g) - std::log(p);
    log_sq += log_e * log_e;
    const double ratio = std::max(g / p, p / g);
    for (int k = 0; k < 3; ++k) within[k] += ratio < thresholds[k];
  }
  const double m = static_cast<double>(gt.size());
  DepthErrors out;
  out.abs_rel = abs_rel / m;
  out.sq_rel = sq_rel / m;
  out.rms = std::sqrt(sq / m);
  out.log_rms = std::sqrt(log_sq / m);
  out.a1 = within[0] / m;
  out.a2 = within[1] / m;
  out.a3 = within[2] / m;
  return out;
}

DepthErrors MeanDepthErrors(const std::vector<DepthErrors>& per_image) {
  if (per_image.empty()) throw std::invalid_argument("MeanDepthErrors: no image");
  DepthErrors mean;
  for (const DepthErrors& e : per_image) {
    mean.abs_rel += e.abs_rel;
    mean.sq_rel += e.sq_rel;
    mean.rms += e.rms;
    mean.log_rms += e.log_rms;
    mean.a1 += e.a1;
    mean.a2 += e.a2;
    mean.a3 += e.a3;
  }
  const double n = static_cast<double>(per_image.size());
  for (double* v : {&mean.abs_rel, &mean.sq_rel, &mean.rms, &mean.log_rms, &mean.a1, &mean.a2, &mean.a3}) *v /= n;
  return mean;
}

double ClipDepth(double depth, double min_depth, double max_depth) {
  if (depth < min_depth) return min_depth;
  if (depth > max_depth) return max_depth;
  return depth;
}

}  // namespace zdepth
