#include "src/optimize/paper_energy.h"

#include <algorithm>

namespace zdepth {
namespace {

constexpr std::size_t kParallelTerms = 200000;
constexpr int kChunk = 4096;

// Ceres cost 1/2 rho(f^2) = weight * (sqrt(f^2 + delta^2) - delta).
std::unique_ptr<ceres::LossFunction> Charbonnier(double weight, double delta) {
  return std::make_unique<ceres::ScaledLoss>(new ceres::SoftLOneLoss(delta), weight / delta,
                                             ceres::TAKE_OWNERSHIP);
}

// Value of a term's functor at x and, with kJet, its derivative in each parameter.
template <bool kJet, typename F, std::size_t N>
double EvaluateTerm(const F& f, const std::array<int, N>& index, const double* x, double* df) {
  if constexpr (kJet) {
    using J = ceres::Jet<double, N>;
    std::array<J, N> p;
    for (std::size_t i = 0; i < N; ++i) p[i] = J(x[index[i]], i);
    J r;
    if constexpr (N == 1) f(&p[0], &r);
    if constexpr (N == 2) f(&p[0], &p[1], &r);
    if constexpr (N == 3) f(&p[0], &p[1], &p[2], &r);
    for (std::size_t i = 0; i < N; ++i) df[i] = r.v[i];
    return r.a;
  } else {
    std::array<double, N> p;
    for (std::size_t i = 0; i < N; ++i) p[i] = x[index[i]];
    double r = 0.0;
    if constexpr (N == 1) f(&p[0], &r);
    if constexpr (N == 2) f(&p[0], &p[1], &r);
    if constexpr (N == 3) f(&p[0], &p[1], &p[2], &r);
    return r;
  }
}

// Adds one term: paper value to per_kind; with kSurrogate, its surrogate to *cost and
// the surrogate's gradient to g.
template <bool kSurrogate, typename F, std::size_t N>
void AddTerm(const F& f, const std::array<int, N>& index, const double* x, double weight,
             const ceres::LossFunction* loss, double* per_kind, double* cost, double* g) {
  double df[N];
  const double value = EvaluateTerm<kSurrogate, F, N>(f, index, x, df);
  *per_kind += value;
  if constexpr (kSurrogate) {
    double slope = weight;  // d cost / d value
    if (loss == nullptr) {
      *cost += weight * value;
    } else {
      double rho[3];
      loss->Evaluate(value * value, rho);
      *cost += 0.5 * rho[0];
      slope = rho[1] * value;
    }
    if (g != nullptr)
      for (std::size_t i = 0; i < N; ++i) g[index[i]] += slope * df[i];
  }
}

}  // namespace

PaperEnergy::PaperEnergy(const StereoLevel& level, int patch_size, const LossWeights& weights,
                         const SurrogateOptions& surrogate, DisparityUnit unit,
                         const DisparityFields& fields)
    : width_(level.width()), height_(level.height()), pixels_(width_ * height_), weights_(weights) {
  for (int k = 0; k < kTermKinds; ++k) {
    scale_[k] = unit == DisparityUnit::kWidth ? TermUnitFactor(kPaperTerms[k], width_) : 1.0;
  }
  if (surrogate.charbonnier) {
    losses_[kReconstructionTerm] = Charbonnier(effective_weight(kReconstructionTerm), surrogate.intensity_delta);
    losses_[kSmoothnessTerm] = Charbonnier(effective_weight(kSmoothnessTerm), surrogate.disparity_delta);
    losses_[kConsistencyTerm] = Charbonnier(effective_weight(kConsistencyTerm), surrogate.disparity_delta);
  }
  for (View v : {View::kLeft, View::kRight}) {
    const int base = v == View::kLeft ? 0 : pixels_;
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        const int i = base + y * width_ + x;
        if (weights.pm > 0.0) patch_.push_back({PatchTerm(level, v, x, y, patch_size), {i}});
        if (weights.vr > 0.0) reconstruction_.push_back({ReconstructionTerm(level, v, x, y), {i}});
        if (weights.ds > 0.0) {
          if (x + 1 < width_) smoothness_.push_back({SmoothnessTerm(level, v, x, y, Axis::kX), {i, i + 1}});
          if (y + 1 < height_) smoothness_.push_back({SmoothnessTerm(level, v, x, y, Axis::kY), {i, i + width_}});
        }
        if (weights.dc > 0.0) consistency_.push_back({x, y, v == View::kLeft ? 0 : 1, 0});
      }
    }
  }
  RebuildConsistencyTaps(FlattenFields(fields).data());
}

double PaperEnergy::effective_weight(int kind) const {
  return weights_.of(kPaperTerms[kind]) * scale_[kind];
}

std::size_t PaperEnergy::num_terms() const {
  return patch_.size() + reconstruction_.size() + smoothness_.size() + consistency_.size();
}

LrConsistencyCost PaperEnergy::ConsistencyFunctor(const ConsistencyTap& t) const {
  return LrConsistencyCost(t.x, width_, t.i0, t.view == 0 ? -1.0 : 1.0);
}

std::array<int, 3> PaperEnergy::ConsistencyIndex(const ConsistencyTap& t) const {
  const int self = (t.view == 0 ? 0 : pixels_) + t.y * width_ + t.x;
  const int other = (t.view == 0 ? pixels_ : 0) + t.y * width_ + t.i0;
  return {self, other, other + 1};
}

int PaperEnergy::RebuildConsistencyTaps(const double* x) {
  int changed = 0;
  for (ConsistencyTap& t : consistency_) {
    const double d = x[(t.view == 0 ? 0 : pixels_) + t.y * width_ + t.x];
    const int i0 = LrConsistencyCost::TapFor(t.x, width_, d, t.view == 0 ? -1.0 : 1.0);
    changed += i0 != t.i0;
    t.i0 = i0;
  }
  return changed;
}

std::vector<Term<LrConsistencyCost, 3>> PaperEnergy::consistency_terms() const {
  std::vector<Term<LrConsistencyCost, 3>> terms;
  terms.reserve(consistency_.size());
  for (const ConsistencyTap& t : consistency_) terms.push_back({ConsistencyFunctor(t), ConsistencyIndex(t)});
  return terms;
}

template <bool kSurrogate>
double PaperEnergy::Accumulate(const double* x, double* gradient,
                               std::array<double, kTermKinds>* per_kind) const {
  const int n = num_parameters();
  double w[kTermKinds];
  for (int k = 0; k < kTermKinds; ++k) w[k] = effective_weight(k);
  if (gradient != nullptr) std::fill(gradient, gradient + n, 0.0);
  double total = 0.0;
  per_kind->fill(0.0);
  // Threads only pay off on large levels; dynamic chunks keep a thread that the OS
  // deschedules (2 shared cores) from holding up the whole evaluation.
#pragma omp parallel if (num_terms() > kParallelTerms)
  {
    std::vector<double> g(kSurrogate && gradient != nullptr ? n : 0, 0.0);
    double* gp = g.empty() ? nullptr : g.data();
    std::array<double, kTermKinds> sums{};
    double cost = 0.0;
#pragma omp for schedule(dynamic, kChunk) nowait
    for (std::size_t i = 0; i < patch_.size(); ++i)
      AddTerm<kSurrogate>(patch_[i].functor, patch_[i].index, x, w[0], nullptr, &sums[0], &cost, gp);
#pragma omp for schedule(dynamic, kChunk) nowait
    for (std::size_t i = 0; i < reconstruction_.size(); ++i)
      AddTerm<kSurrogate>(reconstruction_[i].functor, reconstruction_[i].index, x, w[1],
                          losses_[1].get(), &sums[1], &cost, gp);
#pragma omp for schedule(dynamic, kChunk) nowait
    for (std::size_t i = 0; i < smoothness_.size(); ++i)
      AddTerm<kSurrogate>(smoothness_[i].functor, smoothness_[i].index, x, w[2], losses_[2].get(),
                          &sums[2], &cost, gp);
#pragma omp for schedule(dynamic, kChunk) nowait
    for (std::size_t i = 0; i < consistency_.size(); ++i)
      AddTerm<kSurrogate>(ConsistencyFunctor(consistency_[i]), ConsistencyIndex(consistency_[i]), x,
                          w[3], losses_[3].get(), &sums[3], &cost, gp);
#pragma omp critical
    {
      for (int k = 0; k < kTermKinds; ++k) (*per_kind)[k] += sums[k];
      total += cost;
      if (gp != nullptr)
        for (int i = 0; i < n; ++i) gradient[i] += gp[i];
    }
  }
  return total;
}

PaperObjective PaperEnergy::Objective(const double* x) const {
  std::array<double, kTermKinds> sums;
  Accumulate<false>(x, nullptr, &sums);
  PaperObjective o;
  for (int k = 0; k < kTermKinds; ++k) o.term[k] = sums[k] * scale_[k] / (kLossViews * static_cast<double>(pixels_));
  o.total = WeightedTotal(weights_, o.term[0], o.term[1], o.term[2], o.term[3]);
  return o;
}

double PaperEnergy::Surrogate(const double* x, double* gradient) const {
  std::array<double, kTermKinds> sums;
  return Accumulate<true>(x, gradient, &sums);
}

std::vector<double> FlattenFields(const DisparityFields& fields) {
  std::vector<double> x(fields.left);
  x.insert(x.end(), fields.right.begin(), fields.right.end());
  return x;
}

void UnflattenFields(const std::vector<double>& x, DisparityFields* fields) {
  const std::size_t n = fields->left.size();
  std::copy(x.begin(), x.begin() + n, fields->left.begin());
  std::copy(x.begin() + n, x.begin() + 2 * n, fields->right.begin());
}

}  // namespace zdepth
