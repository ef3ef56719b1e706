#ifndef ZDEPTH_SRC_OPTIMIZE_PAPER_ENERGY_H_
#define ZDEPTH_SRC_OPTIMIZE_PAPER_ENERGY_H_

// The paper's objective (Eq. 2) on one pyramid level, over both disparity fields, as one
// term per pixel and loss, each a cost_functions/ functor (paper_terms.h) evaluated with
// Ceres' forward-mode Jets (the derivative AutoDiffCostFunction would compute):
//
//   L_PM  ZnccPatchCost            on d_v(x, y)                        smooth, in (0, 1]
//   L_VR  ViewReconstructionCost   on d_v(x, y)                        |e|, intensity
//   L_DS  EdgeAwareSmoothnessCost  on d_v(x, y), d_v(x + 1, y) or (x, y + 1)   |dd| e^-|dI|, px
//   L_DC  LrConsistencyCost        on d_v(x, y), d_o(i0, y), d_o(i0 + 1, y)  |e|, px
//
// Two functions of the fields are evaluated from these terms:
// - Objective(): the paper's, with |e| as written (what every report shows);
// - Surrogate(): what the solvers minimise. The L1 terms f = |e| get the Charbonnier
//   function C_delta(f) = sqrt(f^2 + delta^2) - delta, within delta of f, quadratic below
//   delta. It depends on f^2 = e^2 only, so it is smooth in d although |e| is not. It is
//   Ceres' SoftLOneLoss(delta) scaled by w / delta (Ceres cost 1/2 rho(f^2)), the same
//   ceres::LossFunction objects the Levenberg-Marquardt problem uses, so both solvers
//   minimise one function. L_PM is smooth and positive and is used as it is.
//
// L_DC reads the other view between the two taps around x -+ d, chosen for the current d
// (LrConsistencyCost): RebuildConsistencyTaps re-picks them between solves.

#include <array>
#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include "src/optimize/disparity_fields.h"
#include "src/optimize/paper_terms.h"
#include "src/optimize/stereo_levels.h"

namespace zdepth {

struct SurrogateOptions {
  // false: the solvers minimise the paper's form, |e| as written (L-BFGS only: a
  // least-squares problem needs a smooth residual).
  bool charbonnier = true;
  double intensity_delta = 0.01;  // delta of L_VR's Charbonnier, intensity in [0, 1]
  double disparity_delta = 0.1;   // delta of L_DS's and L_DC's, px of the level
};

// The unit of disparity in L_DS and L_DC. kWidth: the definition's (paper_loss.h,
// TermUnitFactor: a fraction of the level's width, so the weights mean the same at
// every level and resolution). kPixel: an ablation only, pixels of the level (the two
// terms W_k times stronger than the paper's weights intend).
enum class DisparityUnit { kWidth, kPixel };

enum TermKind { kPatchTerm = 0, kReconstructionTerm, kSmoothnessTerm, kConsistencyTerm, kTermKinds };

// One level's L_X (per-pixel means of each term, both axes of L_DS summed, Eq. 6,
// averaged over the two views; the definition's ScaleLossTerms), L_DS and L_DC in the
// energy's DisparityUnit, and the weighted total of Eq. 2.
struct PaperObjective {
  std::array<double, kTermKinds> term{};
  double total = 0.0;
};

// A functor and the indices of its parameters in the flat vector x = (d_l, d_r).
template <typename F, int N>
struct Term {
  F functor;
  std::array<int, N> index;
};

class PaperEnergy {
 public:
  PaperEnergy(const StereoLevel& level, int patch_size, const LossWeights& weights,
              const SurrogateOptions& surrogate, DisparityUnit unit, const DisparityFields& fields);

  int num_parameters() const { return 2 * pixels_; }
  std::size_t num_terms() const;
  const LossWeights& weights() const { return weights_; }
  // Weight of each term kind on the functor's value: w times the unit factor.
  double effective_weight(int kind) const;

  // x = (d_l row-major, d_r row-major).
  PaperObjective Objective(const double* x) const;
  // Surrogate value; gradient (num_parameters() values) if not null.
  double Surrogate(const double* x, double* gradient) const;

  // Re-picks the L_DC taps for the disparities in x; returns how many changed.
  int RebuildConsistencyTaps(const double* x);

  // Ceres' loss of each term kind (nullptr for L_PM, and for every term without the
  // Charbonnier layer): cost 1/2 rho(f^2).
  ceres::LossFunction* loss(int kind) const { return losses_[kind].get(); }

  // The terms, for building a least-squares ceres::Problem over the same functors.
  const std::vector<Term<ZnccPatchCost, 1>>& patch_terms() const { return patch_; }
  const std::vector<Term<ViewReconstructionCost, 1>>& reconstruction_terms() const { return reconstruction_; }
  const std::vector<Term<EdgeAwareSmoothnessCost, 2>>& smoothness_terms() const { return smoothness_; }
  std::vector<Term<LrConsistencyCost, 3>> consistency_terms() const;

 private:
  struct ConsistencyTap {
    int x, y, view;  // view 0 left, 1 right
    int i0;
  };
  LrConsistencyCost ConsistencyFunctor(const ConsistencyTap& t) const;
  std::array<int, 3> ConsistencyIndex(const ConsistencyTap& t) const;
  // Sum over all terms of kind's weighted value (surrogate or not) and its gradient.
  template <bool kSurrogate>
  double Accumulate(const double* x, double* gradient, std::array<double, kTermKinds>* per_kind) const;

  const int width_, height_, pixels_;
  const LossWeights weights_;
  std::array<double, kTermKinds> scale_;  // term value = functor value * scale (unit)
  std::array<std::unique_ptr<ceres::LossFunction>, kTermKinds> losses_;
  std::vector<Term<ZnccPatchCost, 1>> patch_;
  std::vector<Term<ViewReconstructionCost, 1>> reconstruction_;
  std::vector<Term<EdgeAwareSmoothnessCost, 2>> smoothness_;
  std::vector<ConsistencyTap> consistency_;
};

// Flattens / unflattens the fields in PaperEnergy's parameter order.
std::vector<double> FlattenFields(const DisparityFields& fields);
void UnflattenFields(const std::vector<double>& x, DisparityFields* fields);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_OPTIMIZE_PAPER_ENERGY_H_
