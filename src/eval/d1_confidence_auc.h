#ifndef ZDEPTH_SRC_EVAL_D1_CONFIDENCE_AUC_H_
#define ZDEPTH_SRC_EVAL_D1_CONFIDENCE_AUC_H_

// The stereo-confidence AUC (Hu & Mordohai, TPAMI 2012; Poggi et al., ICCV 2017) of the D1
// outliers of one image, against its closed-form optimum.
//
// Pixels are taken in decreasing confidence; the ROC value at density p is the D1 rate of
// the first p n pixels. The AUC is the area under that curve over p in (0, 1], integrated
// at the resolution of single pixels (a right Riemann sum, the limit of the usual 5 %
// steps):  AUC = (1/n) sum_{c=1..n} B(c) / c,  B(c) = outliers among the first c pixels.
// Pixels of equal confidence have no order among themselves: inside such a group B grows
// linearly by the group's outlier rate (the expectation over the group's orders), so a
// constant confidence gives AUC = eps exactly.
// The best any confidence can do is to put the eps n outliers last; its curve is
// max(0, (p - (1 - eps)) / p), whose integral over [0, 1] is
//   optimal_auc = eps + (1 - eps) ln(1 - eps)     (= 1 for eps = 1).
// Because that curve increases, the pixel sum of the optimal order lies in
// [optimal_auc, optimal_auc + eps / n], and no order's AUC is below optimal_auc: the
// comparison with the closed form is fair (a 5 % trapezoid of the optimal curve can fall
// below it).
// The ROC is also reported at the densities k / S, k = 1 .. S (c = ceil(k n / S) pixels),
// with the optimal curve at the same densities, for plotting.

#include <cstdint>
#include <vector>

namespace zdepth {

struct D1ConfidenceAuc {
  double eps = 0.0;          // D1 rate of the image, fraction in [0, 1]
  double auc = 0.0;          // of the given confidence
  double optimal_auc = 0.0;  // eps + (1 - eps) ln(1 - eps)
  std::vector<double> roc;          // D1 rate at densities k / S, k = 1 .. S
  std::vector<double> optimal_roc;  // max(0, (p - (1 - eps)) / p) at the same densities
};

double OptimalD1Auc(double eps);

// outlier: 1 = D1 outlier (src/eval/d1_error.h), per evaluated pixel; confidence: same
// length, higher = more confident. Throws std::invalid_argument if the lengths differ, no
// pixel is given, a confidence is NaN or steps < 1.
D1ConfidenceAuc ComputeD1ConfidenceAuc(const std::vector<std::uint8_t>& outlier,
                                       const std::vector<double>& confidence, int steps);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_D1_CONFIDENCE_AUC_H_
