#ifndef ZDEPTH_SRC_OPTIMIZE_LEVEL_SOLVER_H_
#define ZDEPTH_SRC_OPTIMIZE_LEVEL_SOLVER_H_

// Minimises one level's PaperEnergy surrogate with Ceres, in rounds: solve, re-pick the
// L_DC taps (LrConsistencyCost is exact only between the two taps it was built for), and
// solve again, until no tap moves or the rounds run out.
//
// Two solvers over the same functors and losses:
// - L-BFGS through ceres::GradientProblem; its FirstOrderFunction is
//   PaperEnergy::Surrogate (the sum of the functors' values and Jet gradients);
// - Levenberg-Marquardt (ceres::Solve) on a least-squares ceres::Problem of the same
//   functors: L_PM as SqrtResidual<ZnccPatchCost> (1/2 r^2 = w_p L_PM + eps), the L1
//   terms as their plain functor with the energy's Charbonnier loss; a sparse linear
//   solver (flag). The problem is rebuilt each round (new taps).
// Neither uses bounds (a bounded trust region turns every step into a line search); the
// result is clamped to [0, max_disparity], where the sampler's border clamp already
// makes the data terms flat.

#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "src/optimize/disparity_fields.h"
#include "src/optimize/paper_energy.h"

namespace zdepth {

enum class SolverKind { kLevenbergMarquardt, kLbfgs };

struct LevelSolveOptions {
  SolverKind solver = SolverKind::kLbfgs;
  ceres::LinearSolverType linear_solver = ceres::SPARSE_NORMAL_CHOLESKY;  // LM only
  int max_iterations = 25;  // per round
  int max_rounds = 3;       // solves separated by L_DC tap rebuilds
  double function_tolerance = 1e-6;
  int num_threads = 2;
  double max_disparity = 0.0;
};

struct LevelSolveReport {
  PaperObjective before, after;           // the paper's objective, no surrogate
  std::vector<std::string> full_reports;  // Ceres FullReport() of each round
  std::vector<int> rebuilt_taps;          // L_DC taps re-picked after each round
  int iterations = 0;
  double seconds = 0.0;
};

LevelSolveReport SolveLevel(PaperEnergy* energy, const LevelSolveOptions& options,
                            DisparityFields* fields);

const char* SolverName(SolverKind kind);  // "lbfgs", "lm"

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_LEVEL_SOLVER_H_
