#include "src/eval/d1_error.h"

#include <cmath>
#include <stdexcept>

namespace zdepth {

constexpr double kD1AbsolutePx = 3.0;
constexpr double kD1Relative = 0.05;

D1Rule ParseD1Rule(const std::string& text) {
  if (text == "monodepth") return D1Rule::kMonodepth;
  if (text == "devkit") return D1Rule::kDevkit;
  throw std::invalid_argument("--d1_rule must be 'monodepth' or 'devkit', not '" + text + "'");
}

std::string D1RuleName(D1Rule rule) { return rule == D1Rule::kDevkit ? "devkit" : "monodepth"; }

bool IsD1Outlier(double estimate, double gt, D1Rule rule) {
  const double e = std::abs(estimate - gt);
  if (rule == D1Rule::kDevkit) return e > kD1AbsolutePx && e / gt > kD1Relative;
  return e >= kD1AbsolutePx && e / gt >= kD1Relative;
}

double D1All(const std::vector<double>& estimate, const std::vector<double>& gt, D1Rule rule) {
  if (estimate.size() != gt.size()) {
    throw std::invalid_argument("D1All: " + std::to_string(estimate.size()) + " estimates but " +
                                std::to_string(gt.size()) + " GT values");
  }
  if (gt.empty()) throw std::invalid_argument("D1All: no pixel to evaluate (empty mask)");
  std::size_t bad = 0;
  for (std::size_t i = 0; i < gt.size(); ++i) bad += IsD1Outlier(estimate[i], gt[i], rule);
  return 100.0 * static_cast<double>(bad) / static_cast<double>(gt.size());
}

}  // namespace zdepth
