#include "src/gradcheck/ceres_loss_reference.h"

#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "cost_functions/confidence_cost.h"
#include "cost_functions/edge_aware_smoothness_cost.h"
#include "cost_functions/lr_consistency_cost.h"
#include "cost_functions/ssim_cost.h"
#include "cost_functions/view_reconstruction_cost.h"
#include "cost_functions/zncc_patch_cost.h"

namespace zdepth {

namespace {

// Evaluates cost at parameters (one value per block) with Jacobians; adds weight * dr/dp_b
// to *grads[b] (null: not wanted) and returns weight * r.
double EvaluateAndScatter(ceres::CostFunction* cost_function, const std::vector<double>& parameters,
                          double weight, const std::vector<double*>& grads) {
  const std::unique_ptr<ceres::CostFunction> cost(cost_function);
  CHECK_EQ(cost->num_residuals(), 1);
  CHECK_EQ(cost->parameter_block_sizes().size(), parameters.size());
  std::vector<const double*> blocks;
  std::vector<double> jacobian(parameters.size(), 0.0);
  std::vector<double*> jacobians;
  for (std::size_t b = 0; b < parameters.size(); ++b) {
    CHECK_EQ(cost->parameter_block_sizes()[b], 1);
    blocks.push_back(&parameters[b]);
    jacobians.push_back(&jacobian[b]);
  }
  double residual = 0.0;
  CHECK(cost->Evaluate(blocks.data(), &residual, jacobians.data()));
  for (std::size_t b = 0; b < parameters.size(); ++b) {
    if (grads[b] != nullptr) *grads[b] += weight * jacobian[b];
  }
  return weight * residual;
}

double PerPixel(double weight, int width, int height) {
  return weight / (static_cast<double>(width) * static_cast<double>(height));
}

// visit(x, y, k = y * width + x) for every pixel, row-major.
template <typename Visit>
void ForEachPixel(int width, int height, const Visit& visit) {
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) visit(x, y, y * width + x);
}

}  // namespace

void AddPatchMatchingReference(const Image& target_grey, const Image& source_grey, View view,
                               int patch_size, double epsilon, const double* disparity,
                               double weight, double* value, double* grad) {
  const auto source = std::make_shared<const Image>(source_grey);
  const double per_pixel = PerPixel(weight, target_grey.width, target_grey.height);
  ForEachPixel(target_grey.width, target_grey.height, [&](int x, int y, int k) {
    *value += EvaluateAndScatter(ZnccPatchCost::Create(view, target_grey, source, x, y, patch_size, epsilon),
                                 {disparity[k]}, per_pixel, {grad + k});
  });
}

void AddViewReconstructionReference(const Image& target, const Image& source_image, View view,
                                    const double* disparity, double weight, double* value,
                                    double* grad) {
  const auto source = std::make_shared<const Image>(source_image);
  const double per_pixel = PerPixel(weight, target.width, target.height);
  ForEachPixel(target.width, target.height, [&](int x, int y, int k) {
    *value += EvaluateAndScatter(ViewReconstructionCost::Create(view, target, source, x, y),
                                 {disparity[k]}, per_pixel, {grad + k});
  });
}

void AddSmoothnessReference(const Image& image, const double* disparity, double weight,
                            double* value, double* grad) {
  const int w = image.width, h = image.height;
  const double per_pixel = PerPixel(weight, w, h);
  ForEachPixel(w, h, [&](int x, int y, int k) {
    if (x + 1 < w) {
      *value += EvaluateAndScatter(EdgeAwareSmoothnessCost::Create(image, x, y, Axis::kX),
                                   {disparity[k], disparity[k + 1]}, per_pixel, {grad + k, grad + k + 1});
    }
    if (y + 1 < h) {
      *value += EvaluateAndScatter(EdgeAwareSmoothnessCost::Create(image, x, y, Axis::kY),
                                   {disparity[k], disparity[k + w]}, per_pixel, {grad + k, grad + k + w});
    }
  });
}

void AddConsistencyReference(View view, int width, int height, const double* disparity,
                             const double* other, double weight, double* value, double* grad,
                             double* grad_other) {
  const double direction = SampleDirection(view);
  const double per_pixel = PerPixel(weight, width, height);
  ForEachPixel(width, height, [&](int x, int y, int k) {
    const int tap = y * width + LrConsistencyCost::TapFor(x, width, disparity[k], direction);
    *value += EvaluateAndScatter(LrConsistencyCost::Create(x, width, disparity[k], direction),
                                 {disparity[k], other[tap], other[tap + 1]}, per_pixel,
                                 {grad + k, grad_other + tap, grad_other + tap + 1});
  });
}

void AddSsimReference(const Image& target, const Image& source_image, View view, const double* disparity,
                      double weight, double* value, double* grad) {
  const auto source = std::make_shared<const Image>(source_image);
  const int w = target.width, h = target.height;
  const double per_pixel = weight / TermPixelCount(LossTerm::kSsim, w, h);
  ForEachPixel(w, h, [&](int x, int y, int) {
    if (x < 1 || x > w - 2 || y < 1 || y > h - 2) return;
    std::vector<double> window;
    std::vector<double*> window_grads;
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i) {
        const int k = (y + j) * w + (x + i);
        window.push_back(disparity[k]);
        window_grads.push_back(grad + k);
      }
    *value += EvaluateAndScatter(SsimCost::Create(view, target, source, x, y), window, per_pixel, window_grads);
  });
}

LossTerms StereoLossReference(const StereoPyramid& pyramid,
                              const std::array<const double*, kPyramidLevels>& disparity,
                              const StereoLossOptions& options,
                              const std::array<double*, kPyramidLevels>& grad) {
  ScaleViewMeans means{};
  for (int s = 0; s < kPyramidLevels; ++s) {
    const int w = pyramid.width(s), h = pyramid.height(s);
    const std::size_t plane = static_cast<std::size_t>(w) * h;
    // The functors take pixels: p = fraction * W_s, and d L / d fraction = W_s d L / d p.
    std::vector<double> pixels(2 * plane), grad_pixels(2 * plane, 0.0);
    for (std::size_t k = 0; k < 2 * plane; ++k) pixels[k] = disparity[s][k] * static_cast<double>(w);
    // d L_total / d L_X^{s,v} of each term, L_X^{s,v} in the definition's unit.
    std::array<double, kLossTermCount> weight{};
    for (int t = 0; t < kLossTermCount; ++t) {
      weight[t] = kScaleViewMean * TotalWeight(options, kLossTerms[t]) * TermUnitFactor(kLossTerms[t], w);
    }
    for (int v = 0; v < 2; ++v) {
      const View view = v == 0 ? View::kLeft : View::kRight;
      const View other = v == 0 ? View::kRight : View::kLeft;
      const double* d = pixels.data() + v * plane;
      const double* d_other = pixels.data() + (1 - v) * plane;
      double* g = grad_pixels.data() + v * plane;
      double* g_other = grad_pixels.data() + (1 - v) * plane;
      // Per term: the pixel-unit mean of the functors and its gradient (weight 1).
      std::array<double, kLossTermCount> pixel_mean{};
      std::array<std::vector<double>, kLossTermCount> g_term;
      for (auto& gt : g_term) gt.assign(plane, 0.0);
      std::vector<double> g_dc_other(plane, 0.0);
      AddPatchMatchingReference(pyramid.grey(view, s), pyramid.grey(other, s), view, options.patch_sizes[s],
                                options.zncc_epsilon, d, 1.0, &pixel_mean[0], g_term[0].data());
      AddViewReconstructionReference(pyramid.colour(view, s), pyramid.colour(other, s), view, d, 1.0,
                                     &pixel_mean[1], g_term[1].data());
      AddSmoothnessReference(pyramid.colour(view, s), d, 1.0, &pixel_mean[2], g_term[2].data());
      AddConsistencyReference(view, w, h, d, d_other, 1.0, &pixel_mean[3], g_term[3].data(), g_dc_other.data());
      if (TermComputed(options, LossTerm::kSsim)) {
        AddSsimReference(pyramid.colour(view, s), pyramid.colour(other, s), view, d, 1.0, &pixel_mean[4],
                         g_term[4].data());
      }
      for (std::size_t k = 0; k < plane; ++k) {
        for (int t = 0; t < kLossTermCount; ++t) g[k] += weight[t] * g_term[t][k];
        g_other[k] += weight[3] * g_dc_other[k];
      }
      for (int t = 0; t < kLossTermCount; ++t) means[s][t][v] = pixel_mean[t] * TermUnitFactor(kLossTerms[t], w);
    }
    for (std::size_t k = 0; k < 2 * plane; ++k) grad[s][k] += static_cast<double>(w) * grad_pixels[k];
  }
  return CombineScaleViewMeans(means, options);
}

double ConfidenceReference(const double* target_lpm, const double* confidence, std::size_t count,
                           double* grad) {
  const double per_pixel = 1.0 / static_cast<double>(count);
  double value = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    value += EvaluateAndScatter(ConfidenceCost::Create(target_lpm[k]), {confidence[k]}, per_pixel,
                                {grad + k});
  }
  return value;
}

}  // namespace zdepth
