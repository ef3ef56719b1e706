#ifndef ZDEPTH_SRC_OPTIMIZE_PAPER_TERMS_H_
#define ZDEPTH_SRC_OPTIMIZE_PAPER_TERMS_H_

// The per-pixel terms of the paper's objective (Eq. 2, defined once in
// src/losses/paper_loss.h: weights, units, means) for one view of one pyramid level,
// each made from the cost_functions/ functors and nothing else, so the optimiser
// minimises exactly what the network is trained on.
//
//   view   L_PM (Eq. 3-4)                  L_VR (Eq. 5)             L_DS (Eq. 6)     L_DC (Eq. 7)
//   left   ZNCC of I_l(N_x), I_r(N_{x-d})  |I_l(x) - I_r(x - d_l)|  edge-aware, I_l  |d_l - d_r(x - d_l)|
//   right  ZNCC of I_r(N_x), I_l(N_{x+d})  |I_r(x) - I_l(x + d_r)|  edge-aware, I_r  |d_r - d_l(x + d_r)|

#include <memory>

#include "cost_functions/edge_aware_smoothness_cost.h"
#include "cost_functions/lr_consistency_cost.h"
#include "cost_functions/view_reconstruction_cost.h"
#include "cost_functions/zncc_patch_cost.h"
#include "src/image/edge_weight.h"
#include "src/losses/paper_loss.h"
#include "src/optimize/stereo_levels.h"

namespace zdepth {

// L_PM of pixel (x, y) of view v as a function of that view's disparity.
inline ZnccPatchCost PatchTerm(const StereoLevel& level, View v, int x, int y, int patch_size) {
  return v == View::kLeft ? ZnccPatchCost(v, *level.left_grey, level.right_grey, x, y, patch_size)
                          : ZnccPatchCost(v, *level.right_grey, level.left_grey, x, y, patch_size);
}

inline ViewReconstructionCost ReconstructionTerm(const StereoLevel& level, View v, int x, int y) {
  return v == View::kLeft ? ViewReconstructionCost(v, *level.left, level.right, x, y)
                          : ViewReconstructionCost(v, *level.right, level.left, x, y);
}

// One axis of L_DS at (x, y); requires a forward neighbour along axis.
inline EdgeAwareSmoothnessCost SmoothnessTerm(const StereoLevel& level, View v, int x, int y, Axis axis) {
  return EdgeAwareSmoothnessCost(EdgeWeight(v == View::kLeft ? *level.left : *level.right, x, y, axis));
}

// L_DC: an LrConsistencyCost whose taps depend on the current disparities; PaperEnergy
// makes and re-picks them (paper_energy.h, RebuildConsistencyTaps).

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_PAPER_TERMS_H_
