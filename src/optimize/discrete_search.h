#ifndef ZDEPTH_SRC_OPTIMIZE_DISCRETE_SEARCH_H_
#define ZDEPTH_SRC_OPTIMIZE_DISCRETE_SEARCH_H_

// Discrete starting points for the continuous (Ceres) refinement. Local descent on the
// non-convex matching cost only finds the minimum of the basin it starts in (the basin of
// L_PM is about one texture correlation length wide), so each level starts from the
// candidate with the lowest unary cost
//   U_v(x, y, d) = w_p L_PM(x, y; d) + w_v L_VR(x, y; d)
// of the paper's objective (the pixel's own terms of Eq. 2; paper_terms.h), evaluated
// with the very functors the Ceres problem is made of.
//
// - WinnerTakeAll (coarsest level): every integer d in [0, max_disparity].
// - LocalSearch (finer levels): around the upsampled estimate u, the candidates
//     u(x, y) + o              for integer o in [-radius, radius], and
//     u(x + i s, y + j s)      for i, j in {-1, 0, 1}, s = spread (px),
//   the second set bringing the values of both sides of a discontinuity that bilinear
//   upsampling blurred; then `sweeps` rounds of PatchMatch-style propagation [Barnes et
//   al. 2009; Bleyer et al. 2011]: along every row left to right and right to left, then
//   every column down and up, a pixel takes its predecessor's disparity if that lowers
//   its own U. A correct value can so travel across a wrongly initialised region of any
//   size within one sweep, which a fixed candidate window cannot do (a coarse-level error
//   covers 2^k pixels of level 0). Candidates are clamped to [0, max_disparity].

#include "src/optimize/disparity_fields.h"
#include "src/optimize/paper_terms.h"
#include "src/optimize/stereo_levels.h"

namespace zdepth {

// U_v(x, y, d) of one pixel.
class UnaryCost {
 public:
  UnaryCost(const StereoLevel& level, View v, int x, int y, int patch_size, const LossWeights& w)
      : patch_(PatchTerm(level, v, x, y, patch_size)),
        reconstruction_(ReconstructionTerm(level, v, x, y)),
        w_patch_(w.pm),
        w_reconstruction_(w.vr) {}

  double operator()(double d) const {
    double pm = 0.0, vr = 0.0;
    patch_(&d, &pm);
    reconstruction_(&d, &vr);
    return w_patch_ * pm + w_reconstruction_ * vr;
  }

 private:
  const ZnccPatchCost patch_;
  const ViewReconstructionCost reconstruction_;
  const double w_patch_, w_reconstruction_;
};

struct LocalSearchOptions {
  int radius = 2;  // px at the level
  int spread = 2;  // px at the level: one pixel of the coarser level
  int sweeps = 2;  // propagation rounds (each: rows both ways, columns both ways)
};

void WinnerTakeAll(const StereoLevel& level, int patch_size, const LossWeights& w,
                   double max_disparity, DisparityFields* fields);

void LocalSearch(const StereoLevel& level, int patch_size, const LossWeights& w,
                 double max_disparity, const LocalSearchOptions& options, DisparityFields* fields);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_DISCRETE_SEARCH_H_
