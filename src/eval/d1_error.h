#ifndef ZDEPTH_SRC_EVAL_D1_ERROR_H_
#define ZDEPTH_SRC_EVAL_D1_ERROR_H_

// KITTI 2015's D1 outlier: a pixel with GT disparity g and estimate d is bad when its error
// e = |d - g| is large in pixels AND relative to g. Two readings of the thresholds exist:
//   kMonodepth: e >= 3 && e / g >= 0.05   (monodepth's evaluate_kitti.py; the published
//                                           self-supervised tables, the paper's 29.612 included)
//   kDevkit:    e >  3 && e / g >  0.05   (the KITTI stereo devkit, strict)
// They differ only for pixels exactly on a threshold, e.g. e = 3 px at g = 40 px.
// D1-all = 100 * #bad / #evaluated (percent) over the evaluated pixels.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace zdepth {

enum class D1Rule { kMonodepth, kDevkit };

// "monodepth" / "devkit"; throws std::invalid_argument naming the text otherwise.
D1Rule ParseD1Rule(const std::string& text);
std::string D1RuleName(D1Rule rule);

bool IsD1Outlier(double estimate, double gt, D1Rule rule);

// Percent of bad pixels among the evaluated ones (same length vectors, gt > 0).
// Throws std::invalid_argument if the lengths differ or nothing is evaluated.
double D1All(const std::vector<double>& estimate, const std::vector<double>& gt, D1Rule rule);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_D1_ERROR_H_
