#ifndef ZDEPTH_SRC_OPTIMIZE_DISPARITY_RANGE_H_
#define ZDEPTH_SRC_OPTIMIZE_DISPARITY_RANGE_H_

// The disparity search range [0, max_d] when the user gives none, estimated from the pair
// itself so that one rule serves any rectified pair (and every method of a comparison gets
// the same range): at the coarsest pyramid level, winner-take-all of the unary U
// (discrete_search.h) over [0, search_fraction * W_c] for both views. A left pixel is
// reliable when it passes a left-right check (|d_l(x) - d_r(x - d_l(x))| <= 1 coarse px)
// and equals the median of its 3x3 neighbourhood (isolated WTA outliers do not). Then
//   max_d = 1.5 * p99 + 1 coarse px   (p99: 99th percentile of the reliable d_l),
// in px of the given (finest) image, at most search_fraction * W. The percentile ignores
// the false matches that survive the checks; the factor 1.5 covers the thin tail of near
// structures a percentile cuts off (on Aloe the GT's maximum is 1.42 x its 99th
// percentile), the extra pixel what the coarse level rounds away.

#include "src/image/image.h"
#include "src/optimize/coarse_to_fine.h"

namespace zdepth {

struct DisparityRangeEstimate {
  double max_disparity = 0.0;   // px at the given resolution
  double reliable_fraction = 0.0;  // coarse left pixels found reliable
};

DisparityRangeEstimate EstimateMaxDisparity(const Image& left, const Image& right,
                                            const DisparityOptimizerOptions& options,
                                            double search_fraction = 1.0 / 3.0);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_DISPARITY_RANGE_H_
