#ifndef ZDEPTH_COST_FUNCTIONS_SQRT_RESIDUAL_H_
#define ZDEPTH_COST_FUNCTIONS_SQRT_RESIDUAL_H_

// Least-squares form of a non-negative per-pixel loss functor F (any functor of this
// folder): residual r = sqrt(2 (w * l + eps)), so Ceres' cost 1/2 r^2 = w * l + eps.
// Summing these residual blocks in a ceres::Problem therefore minimises the same
// weighted sum of losses (plus a constant) as the paper. eps > 0 keeps dr/dl finite at
// l = 0; the Gauss-Newton Hessian it implies for an L1 term |e| is 1 / (2 |e| + 2 eps),
// iteratively reweighted least squares for L1.

#include <cmath>
#include <utility>

#include <ceres/ceres.h>

namespace zdepth {

template <typename F>
struct SqrtResidual {
  SqrtResidual(F loss, double weight, double epsilon)
      : loss(std::move(loss)), weight(weight), epsilon(epsilon) {}

  template <typename T, typename... Parameters>
  bool operator()(const T* const p0, Parameters... rest) const {
    return Evaluate(p0, rest...);
  }

  const F loss;
  const double weight;
  const double epsilon;

 private:
  // The last argument is the residual; all before it are parameter blocks.
  template <typename T>
  bool Finish(const T& l, T* residual) const {
    using std::sqrt;
    residual[0] = sqrt(T(2.0) * (T(weight) * l + T(epsilon)));
    return true;
  }
  template <typename T>
  bool Evaluate(const T* const p0, T* residual) const {
    T l;
    return loss(p0, &l) && Finish(l, residual);
  }
  template <typename T>
  bool Evaluate(const T* const p0, const T* const p1, T* residual) const {
    T l;
    return loss(p0, p1, &l) && Finish(l, residual);
  }
  template <typename T>
  bool Evaluate(const T* const p0, const T* const p1, const T* const p2, T* residual) const {
    T l;
    return loss(p0, p1, p2, &l) && Finish(l, residual);
  }
};

}  // namespace zdepth

#endif  // ZDEPTH_COST_FUNCTIONS_SQRT_RESIDUAL_H_
