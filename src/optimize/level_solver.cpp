#include "src/optimize/level_solver.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "cost_functions/sqrt_residual.h"

namespace zdepth {
namespace {

class SurrogateFunction : public ceres::FirstOrderFunction {
 public:
  explicit SurrogateFunction(const PaperEnergy* energy) : energy_(energy) {}
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    *cost = energy_->Surrogate(x, gradient);
    return true;
  }
  int NumParameters() const override { return energy_->num_parameters(); }

 private:
  const PaperEnergy* energy_;
};

std::string SolveLbfgs(const PaperEnergy& energy, const LevelSolveOptions& o, std::vector<double>* x,
                       int* iterations) {
  ceres::GradientProblem problem(new SurrogateFunction(&energy));
  ceres::GradientProblemSolver::Options options;
  options.line_search_direction_type = ceres::LBFGS;
  options.max_num_iterations = o.max_iterations;
  options.function_tolerance = o.function_tolerance;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, x->data(), &summary);
  *iterations += static_cast<int>(summary.iterations.size()) - 1;
  return summary.FullReport();
}

template <typename F, int N>
struct AutoDiffFor;
template <typename F>
struct AutoDiffFor<F, 1> { using Type = ceres::AutoDiffCostFunction<F, 1, 1>; };
template <typename F>
struct AutoDiffFor<F, 2> { using Type = ceres::AutoDiffCostFunction<F, 1, 1, 1>; };
template <typename F>
struct AutoDiffFor<F, 3> { using Type = ceres::AutoDiffCostFunction<F, 1, 1, 1, 1>; };

template <typename F, int N>
void AddBlock(ceres::Problem* problem, const Term<F, N>& t, ceres::LossFunction* loss, double* x) {
  auto* cost = new typename AutoDiffFor<F, N>::Type(new F(t.functor));
  std::vector<double*> blocks;
  for (int i = 0; i < N; ++i) blocks.push_back(x + t.index[i]);
  problem->AddResidualBlock(cost, loss, blocks);
}

std::string SolveLm(const PaperEnergy& energy, const LevelSolveOptions& o, std::vector<double>* x,
                    int* iterations) {
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  using PatchBlock = SqrtResidual<ZnccPatchCost>;
  constexpr double kSqrtEpsilon = 1e-9;  // 1/2 r^2 = w_p L_PM + eps; L_PM > 0 keeps r smooth
  for (const auto& t : energy.patch_terms()) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PatchBlock, 1, 1>(
                                 new PatchBlock(t.functor, energy.effective_weight(kPatchTerm), kSqrtEpsilon)),
                             nullptr, x->data() + t.index[0]);
  }
  for (const auto& t : energy.reconstruction_terms()) AddBlock(&problem, t, energy.loss(kReconstructionTerm), x->data());
  for (const auto& t : energy.smoothness_terms()) AddBlock(&problem, t, energy.loss(kSmoothnessTerm), x->data());
  for (const auto& t : energy.consistency_terms()) AddBlock(&problem, t, energy.loss(kConsistencyTerm), x->data());

  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = o.linear_solver;
  options.max_num_iterations = o.max_iterations;
  options.function_tolerance = o.function_tolerance;
  options.num_threads = o.num_threads;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  *iterations += static_cast<int>(summary.iterations.size()) - 1;
  return summary.FullReport();
}

}  // namespace

const char* SolverName(SolverKind kind) { return kind == SolverKind::kLbfgs ? "lbfgs" : "lm"; }

LevelSolveReport SolveLevel(PaperEnergy* energy, const LevelSolveOptions& options,
                            DisparityFields* fields) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> x = FlattenFields(*fields);
  LevelSolveReport report;
  report.before = energy->Objective(x.data());
  for (int round = 0; round < options.max_rounds; ++round) {
    report.full_reports.push_back(options.solver == SolverKind::kLbfgs
                                      ? SolveLbfgs(*energy, options, &x, &report.iterations)
                                      : SolveLm(*energy, options, &x, &report.iterations));
    for (double& d : x) d = std::clamp(d, 0.0, options.max_disparity);
    const int rebuilt = energy->RebuildConsistencyTaps(x.data());
    report.rebuilt_taps.push_back(rebuilt);
    if (rebuilt == 0) break;
  }
  report.after = energy->Objective(x.data());
  UnflattenFields(x, fields);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace zdepth
