#ifndef ZDEPTH_SRC_NN_LAYER_GRADCHECK_H_
#define ZDEPTH_SRC_NN_LAYER_GRADCHECK_H_

// Finite-difference verification of every layer's backward pass and of DepthNet end to end,
// in double precision, each returning the project's shared GradientCheckRow (printed by
// experiments/gradcheck, asserted by tests/nn_layer_gradcheck_test.cpp).
//
// Method: a random linear read-out L = sum r * output (r fixed), so dL/doutput = r goes into
// the backward pass; every checked entry theta is compared with the central difference
// (L(theta + h) - L(theta - h)) / 2h. Relative error per entry as in gradient_comparison.h with
// the absolute floor 1e-3 * max |finite difference| of the check (so entries that are ~0
// compare on the scale of the check's gradients). Tolerance 1e-6.
//
// Rows (the keys of results/gradcheck/summary.json "layers"):
//   conv_s1   k = 1, 3, 5 (stride 1), odd image sizes, dInput, dWeight, dBias, with ELU epilogue for k = 3
//   conv_s2   k = 3, 7 (stride 2), odd and even sizes (border padding), dInput, dWeight, dBias
//   upsample, concat, elu, sigmoid (scaled by 0.3 and 1), scale
//   depthnet  DepthNet (tiny channels, 128 x 128, batch 1) on a random subset of weights/biases,
//             several seeds, four-point stencil
// and the negative controls: each layer's production backward with a test-only fault
// (backward_fault.h) must fail the same check.

#include <cstdint>
#include <vector>

#include "src/common/gradient_comparison.h"

namespace zdepth::nn {

constexpr double kLayerCheckTolerance = 1e-6;

struct LayerCheckOptions {
  std::uint64_t seed = 7;
  int depthnet_entries_per_tensor = 2;  // random weights (and biases) per DepthNet tensor
  int depthnet_batch = 1;
  // DepthNet: independent nets (initialisation, biases, input, read-out and sampled entries
  // from seed + 100 k, k < depthnet_seeds), each entry by the four-point stencil with this
  // step: rounding noise ~ eps |L| / h against the error when a perturbation moves an ELU
  // input across 0 (its second derivative jumps there).
  int depthnet_seeds = 3;
  double depthnet_step = 1e-5;
};

GradientCheckRow CheckConvStride1(const LayerCheckOptions& options);
GradientCheckRow CheckConvStride2(const LayerCheckOptions& options);
GradientCheckRow CheckUpsample(const LayerCheckOptions& options);
GradientCheckRow CheckConcat(const LayerCheckOptions& options);
GradientCheckRow CheckElu(const LayerCheckOptions& options);
GradientCheckRow CheckSigmoid(const LayerCheckOptions& options);
GradientCheckRow CheckScale(const LayerCheckOptions& options);
GradientCheckRow CheckDepthNet(const LayerCheckOptions& options);

// The negative controls: the checks of conv (stride 1 and 2), upsample, concat, ELU,
// sigmoid and DepthNet end to end, each run with a ScopedBackwardFault of its layer kind
// (backward_fault.h; DepthNet with the conv fault, one seed), rows named "<check>_faulty".
// Every row's passed() must be false.
std::vector<GradientCheckRow> RunLayerNegativeControls(const LayerCheckOptions& options = LayerCheckOptions());

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_LAYER_GRADCHECK_H_
