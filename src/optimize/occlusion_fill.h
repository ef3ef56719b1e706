#ifndef ZDEPTH_SRC_OPTIMIZE_OCCLUSION_FILL_H_
#define ZDEPTH_SRC_OPTIMIZE_OCCLUSION_FILL_H_

// Left-right check and background fill, the classical treatment of half-occlusions
// (Hirschmueller 2008, Sec. 3.5 / 4.3): not part of the paper's objective, an added
// ingredient. A pixel of one view seen by no pixel of the other has no correct match, so
// its data terms (L_PM, L_VR) are meaningless; the two estimates then disagree. A left
// pixel is consistent when
//   |d_l(x, y) - d_r(x - d_l(x, y), y)| <= tolerance     (d_r read with the shared sampler)
// and x - d_l >= 0 (its match lies inside the right image); the right view likewise with
// x + d_r. An inconsistent pixel takes the smaller (farther, background) of the nearest
// consistent disparities left and right of it on its row, because the surface hidden
// behind an occluding edge is the one farther away. Rows with no consistent pixel stay.
// The optimiser checks the finest level twice, on the discrete estimate and after the
// Ceres refinement, and fills a pixel that fails either: the refinement couples the two
// views through L_DC and can make an occluded pixel agree with a wrong value.

#include <vector>

#include "src/optimize/disparity_fields.h"

namespace zdepth {

struct OcclusionFillReport {
  std::size_t filled_left = 0, filled_right = 0;  // pixels replaced per view
};

// Per view, true where the pixel passes the left-right check.
struct ConsistencyMasks {
  std::vector<bool> left, right;
};

ConsistencyMasks CheckConsistency(const DisparityFields& fields, double tolerance);

// Pixels consistent in both a and b (a pixel flagged by either check is filled).
ConsistencyMasks Intersect(const ConsistencyMasks& a, const ConsistencyMasks& b);

OcclusionFillReport FillInconsistentPixels(const ConsistencyMasks& masks, DisparityFields* fields);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_OCCLUSION_FILL_H_
