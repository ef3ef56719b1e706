#include "src/gradcheck/loss_gradient_checks.h"

#include <array>
#include <cstddef>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "src/common/uniform_values.h"
#include "src/gradcheck/ceres_loss_reference.h"
#include "src/losses/confidence_loss.h"
#include "src/losses/ssim_loss.h"
#include "src/losses/stereo_pyramid.h"

namespace zdepth {

namespace {

const std::pair<int, int> kTermSizes[] = {{64, 32}, {37, 21}};   // (W, H)
const std::pair<int, int> kTotalSizes[] = {{64, 32}, {72, 40}};  // coarsest 8x4 and 9x5

Image RandomImage(int width, int height, int channels, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Image image(width, height, channels);
  for (float& v : image.data) v = static_cast<float>(u(*rng));
  return image;
}

GradientCheckRow NewRow(const std::string& name, const LossCheckConfig& config) {
  GradientCheckRow row;
  row.name = name;
  row.tolerance = config.tolerance;
  row.floor = config.floor;
  return row;
}

void CompareValue(double analytic, double reference, GradientCheckRow* row) {
  CompareGradients(&analytic, &reference, 1, row);
}

// One random pair and both views' random pixel disparities.
struct PairData {
  Image left, right, left_grey, right_grey;
  std::vector<double> disparity[2];  // (H, W) pixels, [left, right]
  const Image& colour(View v) const { return v == View::kLeft ? left : right; }
  const Image& grey(View v) const { return v == View::kLeft ? left_grey : right_grey; }
};

PairData RandomPair(int w, int h, std::mt19937* rng) {
  PairData p;
  p.left = RandomImage(w, h, 3, rng);
  p.right = RandomImage(w, h, 3, rng);
  p.left_grey = ToGrey(p.left);
  p.right_grey = ToGrey(p.right);
  for (auto& d : p.disparity) d = UniformValues(static_cast<std::size_t>(w) * h, -0.1 * w, 0.35 * w, rng);
  return p;
}

View Other(View v) { return v == View::kLeft ? View::kRight : View::kLeft; }
int Index(View v) { return v == View::kLeft ? 0 : 1; }

// An analytic and a reference gradient of one comparison, zeroed.
struct Gradients {
  explicit Gradients(std::size_t size) : analytic(size, 0.0), reference(size, 0.0) {}
  void FoldInto(double value, double ref_value, GradientCheckRow* row) const {
    CompareValue(value, ref_value, row);
    CompareGradients(analytic.data(), reference.data(), analytic.size(), row);
  }
  std::vector<double> analytic, reference;
};

// check(pair, view, &row) for both views of one random pair of each of kTermSizes.
template <typename Check>
GradientCheckRow CheckOnRandomPairs(const std::string& name, const LossCheckConfig& config,
                                    unsigned seed_offset, const Check& check) {
  GradientCheckRow row = NewRow(name, config);
  std::mt19937 rng(config.seed + seed_offset);
  for (const auto& [w, h] : kTermSizes) {
    const PairData p = RandomPair(w, h, &rng);
    for (View view : {View::kLeft, View::kRight}) check(p, view, &row);
  }
  return row;
}

}  // namespace

GradientCheckRow CheckPatchMatchingGradient(const LossCheckConfig& config) {
  return CheckOnRandomPairs("pm", config, 0, [](const PairData& p, View view, GradientCheckRow* row) {
    const std::vector<double>& d = p.disparity[Index(view)];
    for (int n : {5, 7, 9}) {
      Gradients g(d.size());
      PatchMatchingCache cache;
      const double value = PatchMatchingForward(p.grey(view), p.grey(Other(view)), view, n, kZnccEpsilon,
                                                d.data(), 1.0, static_cast<double*>(nullptr), &cache);
      PatchMatchingBackward(cache, 1.0, g.analytic.data());
      double ref_value = 0.0;
      AddPatchMatchingReference(p.grey(view), p.grey(Other(view)), view, n, kZnccEpsilon, d.data(), 1.0,
                                &ref_value, g.reference.data());
      g.FoldInto(value, ref_value, row);
    }
  });
}

GradientCheckRow CheckViewReconstructionGradient(const LossCheckConfig& config) {
  return CheckOnRandomPairs("vr", config, 1, [](const PairData& p, View view, GradientCheckRow* row) {
    const std::vector<double>& d = p.disparity[Index(view)];
    Gradients g(d.size());
    ViewReconstructionCache cache;
    const double value = ViewReconstructionForward(p.colour(view), p.colour(Other(view)), view, d.data(),
                                                   1.0, static_cast<double*>(nullptr), &cache);
    ViewReconstructionBackward(cache, 1.0, g.analytic.data());
    double ref_value = 0.0;
    AddViewReconstructionReference(p.colour(view), p.colour(Other(view)), view, d.data(), 1.0, &ref_value,
                                   g.reference.data());
    g.FoldInto(value, ref_value, row);
  });
}

GradientCheckRow CheckSmoothnessGradient(const LossCheckConfig& config) {
  return CheckOnRandomPairs("ds", config, 2, [](const PairData& p, View view, GradientCheckRow* row) {
    const std::vector<double>& d = p.disparity[Index(view)];
    Gradients g(d.size());
    const EdgeWeightMaps weights = ComputeEdgeWeightMaps(p.colour(view));
    const double value = DisparitySmoothnessForward(weights, d.data(), 1.0, static_cast<double*>(nullptr));
    DisparitySmoothnessBackward(weights, d.data(), 1.0, 1.0, g.analytic.data());
    double ref_value = 0.0;
    AddSmoothnessReference(p.colour(view), d.data(), 1.0, &ref_value, g.reference.data());
    g.FoldInto(value, ref_value, row);
  });
}

GradientCheckRow CheckConsistencyGradient(const LossCheckConfig& config) {
  return CheckOnRandomPairs("dc", config, 3, [](const PairData& p, View view, GradientCheckRow* row) {
    const std::vector<double>& d = p.disparity[Index(view)];
    const std::vector<double>& other = p.disparity[Index(Other(view))];
    const int w = p.left.width, h = p.left.height;
    // [this view's map, the other view's map], side by side.
    Gradients g(2 * d.size());
    double* grad = g.analytic.data();
    double* ref_grad = g.reference.data();
    LrConsistencyCache cache;
    const double value = LrConsistencyForward(view, w, h, d.data(), other.data(), 1.0,
                                              static_cast<double*>(nullptr), &cache);
    LrConsistencyBackward(cache, 1.0, grad, grad + d.size());
    double ref_value = 0.0;
    AddConsistencyReference(view, w, h, d.data(), other.data(), 1.0, &ref_value, ref_grad,
                            ref_grad + d.size());
    g.FoldInto(value, ref_value, row);
  });
}

GradientCheckRow CheckSsimGradient(const LossCheckConfig& config) {
  GradientCheckRow row = NewRow("ssim", config);
  std::mt19937 rng(config.seed + 6);
  for (const auto& [w, h] : {std::pair{64, 32}, {37, 21}, {5, 3}}) {
    const PairData p = RandomPair(w, h, &rng);
    for (View view : {View::kLeft, View::kRight}) {
      const std::vector<double>& d = p.disparity[Index(view)];
      Gradients g(d.size());
      SsimCache cache;
      const double value = SsimForward(p.colour(view), p.colour(Other(view)), view, d.data(), 1.0,
                                       static_cast<double*>(nullptr), &cache);
      SsimBackward(cache, 1.0, g.analytic.data());
      double ref_value = 0.0;
      AddSsimReference(p.colour(view), p.colour(Other(view)), view, d.data(), 1.0, &ref_value, g.reference.data());
      g.FoldInto(value, ref_value, &row);
    }
  }
  return row;
}

GradientCheckRow CheckTotalGradient(const LossCheckConfig& config, LossTerm flipped, AppearanceLoss appearance) {
  std::string name = appearance == AppearanceLoss::kSsimL1 ? "total (ssim_l1)" : "total";
  if (flipped != LossTerm::kNone) name += ", " + LossTermName(flipped) + " backward sign flipped";
  GradientCheckRow row = NewRow(name, config);
  std::mt19937 rng(config.seed + 4);
  StereoLossOptions options;
  options.flipped_backward = flipped;
  options.appearance = appearance;
  for (const auto& [w, h] : kTotalSizes) {
    const StereoPyramid pyramid = BuildStereoPyramid(RandomImage(w, h, 3, &rng), RandomImage(w, h, 3, &rng));
    std::array<std::vector<double>, kPyramidLevels> disparity, grad, ref_grad;
    std::array<const double*, kPyramidLevels> disparity_ptr;
    std::array<double*, kPyramidLevels> grad_ptr, ref_grad_ptr;
    for (int s = 0; s < kPyramidLevels; ++s) {
      const std::size_t size = 2 * pyramid.left[s].plane_size();
      disparity[s] = UniformValues(size, -0.02, 0.32, &rng);
      grad[s].assign(size, 0.0);
      ref_grad[s].assign(size, 0.0);
      disparity_ptr[s] = disparity[s].data();
      grad_ptr[s] = grad[s].data();
      ref_grad_ptr[s] = ref_grad[s].data();
    }
    const LossTerms terms = StereoLossForwardBackward<double>(pyramid, disparity_ptr, grad_ptr, 1.0, options);
    const LossTerms ref = StereoLossReference(pyramid, disparity_ptr, options, ref_grad_ptr);
    for (const auto& [a, b] : {std::pair{terms.pm, ref.pm}, {terms.vr, ref.vr}, {terms.ds, ref.ds},
                               {terms.dc, ref.dc}, {terms.ssim, ref.ssim}, {terms.total, ref.total}}) {
      CompareValue(a, b, &row);
    }
    for (int s = 0; s < kPyramidLevels; ++s) CompareGradients(grad[s].data(), ref_grad[s].data(), grad[s].size(), &row);
  }
  return row;
}

GradientCheckRow CheckConfidenceGradient(const LossCheckConfig& config) {
  GradientCheckRow row = NewRow("conf", config);
  std::mt19937 rng(config.seed + 5);
  const std::size_t count = 64 * 32;
  const std::vector<double> target = UniformValues(count, 0.0, 1.0, &rng);
  const std::vector<double> confidence = UniformValues(count, 0.0, 1.0, &rng);
  std::vector<double> grad(count, 0.0), ref_grad(count, 0.0);
  const double value = ConfidenceLoss(target.data(), confidence.data(), count, grad.data(), 1.0);
  const double ref_value = ConfidenceReference(target.data(), confidence.data(), count, ref_grad.data());
  CompareValue(value, ref_value, &row);
  CompareGradients(grad.data(), ref_grad.data(), count, &row);
  return row;
}

}  // namespace zdepth
