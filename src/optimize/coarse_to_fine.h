#ifndef ZDEPTH_SRC_OPTIMIZE_COARSE_TO_FINE_H_
#define ZDEPTH_SRC_OPTIMIZE_COARSE_TO_FINE_H_

// Per-image disparity optimisation of the paper's objective (Eq. 2), coarse to fine over
// the 4-level pyramid (the paper's scales 1/8, 1/4, 1/2, 1 with patch sizes 9, 7, 5, 5):
//
//   coarsest level:  d_l, d_r <- winner-take-all of the unary U over [0, max_d]   (discrete_search.h)
//   every level k:   [k < coarsest] d <- bilinear upsampling of level k+1, times W_k / W_{k+1},
//                                    then LocalSearch (candidates + propagation)
//                    d <- Ceres minimisation of the level's L_total surrogate, with the
//                         L_DC taps re-picked between rounds                 (level_solver.h)
//   finest level:    left-right check (before and after the refinement) + background fill
//                    of the inconsistent pixels (occlusion_fill.h; an added ingredient, flag)
//
// Both views are estimated (L_DC couples them); the result is d_l of level 0.

#include <functional>
#include <string>
#include <vector>

#include "src/image/image.h"
#include "src/optimize/discrete_search.h"
#include "src/optimize/disparity_fields.h"
#include "src/optimize/level_solver.h"
#include "src/optimize/occlusion_fill.h"
#include "src/optimize/paper_energy.h"

namespace zdepth {

struct DisparityOptimizerOptions {
  LossWeights weights;
  std::vector<int> patch_sizes = {5, 5, 7, 9};  // level 0 (finest) first; one per level
  DisparityUnit unit = DisparityUnit::kWidth;
  SurrogateOptions surrogate;
  LocalSearchOptions search;
  LevelSolveOptions solve;     // max_disparity is set per level
  double max_disparity = 0.0;  // px at level 0, > 0
  bool refine = true;          // false: the discrete stages only (for ablations)
  int finest_refined_level = 0;  // Ceres runs on levels >= this one (solver comparisons)
  // Added ingredient (occlusion_fill.h): left-right check + background fill.
  bool fill_occlusions = true;
  double fill_tolerance = 1.0;    // px at the level
  bool fill_every_level = false;  // false: after the finest level only
};

struct LevelReport {
  int level = 0, width = 0, height = 0, patch_size = 0;
  double max_disparity = 0.0;   // px at this level
  double search_seconds = 0.0;  // discrete stage
  PaperObjective after_search;  // the paper's objective after the discrete stage
  bool refined = false;
  LevelSolveReport solve;       // when refined
  OcclusionFillReport fill;     // pixels replaced after the level (if filled)
};

struct DisparityOptimizerResult {
  DisparityFields fields;  // level 0
  std::vector<LevelReport> levels;  // coarsest first
  double seconds = 0.0;
};

// Throws std::invalid_argument for inconsistent options (no level, bad patch size, ...).
void ValidateOptimizerOptions(const DisparityOptimizerOptions& options);

DisparityOptimizerResult OptimizeDisparity(
    const Image& left, const Image& right, const DisparityOptimizerOptions& options,
    const std::function<void(const std::string&)>& progress = nullptr);

// Local descent of Eq. 2 from given fields, and nothing else: level 0 only (the pair as
// given, patch_sizes[0]), the Ceres minimisation of its surrogate as above (options.solve;
// options.search, fill_occlusions and the coarser patch sizes are not used). initial is
// resampled to the pair's size (UpsampleFields). What it converges to is the minimum of
// the basin initial lies in: the photometric terms see a disparity change only through the
// bilinear sampler's two taps, so a pixel whose estimate is several px off its match is not
// drawn to it. It answers whether a state (a net's prediction) is a local minimum of Eq. 2.
// Throws std::invalid_argument as ValidateOptimizerOptions, or for empty initial fields.
DisparityOptimizerResult RefineDisparity(const Image& left, const Image& right,
                                         const DisparityOptimizerOptions& options,
                                         const DisparityFields& initial);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_COARSE_TO_FINE_H_
