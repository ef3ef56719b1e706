#include "src/nn/layer_gradcheck.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "src/common/uniform_values.h"
#include "src/nn/activation.h"
#include "src/nn/backward_fault.h"
#include "src/nn/concat.h"
#include "src/nn/conv2d.h"
#include "src/nn/depth_net.h"
#include "src/nn/upsample.h"

namespace zdepth::nn {

namespace {

// Pairs (analytic, finite difference) of one check, compared at the end with the floor
// 1e-3 * max |finite difference|.
struct Comparison {
  std::vector<double> analytic, numeric;
  void Add(double a, double n) {
    analytic.push_back(a);
    numeric.push_back(n);
  }
  GradientCheckRow Row(const std::string& name) const {
    GradientCheckRow row;
    row.name = name;
    row.tolerance = kLayerCheckTolerance;
    double scale = 0.0;
    for (double v : numeric) scale = std::max(scale, std::abs(v));
    row.floor = std::max(1e-3 * scale, 1e-300);
    CompareGradients(analytic.data(), numeric.data(), analytic.size(), &row);
    return row;
  }
};

// L = sum r_i y_i, accumulated in long double so that the difference of two nearby values of
// L keeps the digits the finite difference needs.
double Readout(const double* y, const std::vector<double>& r) {
  long double sum = 0.0L;
  for (std::size_t i = 0; i < r.size(); ++i) sum += static_cast<long double>(r[i]) * y[i];
  return static_cast<double>(sum);
}

template <typename Eval>
double CentralDifference(double* theta, double h, Eval&& loss) {
  const double saved = *theta;
  *theta = saved + h;
  const double plus = loss();
  *theta = saved - h;
  const double minus = loss();
  *theta = saved;
  return (plus - minus) / (2.0 * h);
}

// The fourth-order stencil (-f(2h) + 8 f(h) - 8 f(-h) + f(-2h)) / 12h: its O(h^4) truncation
// error allows a step large enough that the forward's rounding noise, ~eps |L| / h, stays far
// below the tolerance.
template <typename Eval>
double FourPointDifference(double* theta, double h, Eval&& loss) {
  const double saved = *theta;
  double f[4];
  const double offsets[4] = {2.0 * h, h, -h, -2.0 * h};
  for (int k = 0; k < 4; ++k) {
    *theta = saved + offsets[k];
    f[k] = loss();
  }
  *theta = saved;
  return (-f[0] + 8.0 * f[1] - 8.0 * f[2] + f[3]) / (12.0 * h);
}

// One convolution: dInput, dWeight and dBias for every entry.
void ConvCase(Conv2dShape s, std::mt19937_64* rng, Comparison* cmp) {
  auto in = UniformValues(s.in_count(), -1.0, 1.0, rng);
  auto w = UniformValues(s.weight_count(), -0.5, 0.5, rng);
  auto b = UniformValues(s.out_channels, -0.3, 0.3, rng);
  const auto r = UniformValues(s.out_count(), -1.0, 1.0, rng);
  std::vector<double> out(s.out_count());
  auto loss = [&] {
    Conv2dForward<double>(s, in.data(), w.data(), b.data(), out.data(), nullptr);
    return Readout(out.data(), r);
  };
  loss();
  std::vector<double> g = r, din(s.in_count()), dw(s.weight_count(), 0.0), db(s.out_channels, 0.0);
  Conv2dBackward<double>(s, in.data(), w.data(), out.data(), g.data(), din.data(), false, dw.data(), db.data(),
                         nullptr);
  // The conv is linear in each argument, so a large step only costs rounding; the ELU case
  // needs a small one (its second derivative jumps at 0).
  const double h = s.activation == Activation::kIdentity ? 1e-3 : 1e-6;
  for (std::size_t i = 0; i < in.size(); ++i) cmp->Add(din[i], CentralDifference(&in[i], h, loss));
  for (std::size_t i = 0; i < w.size(); ++i) cmp->Add(dw[i], CentralDifference(&w[i], h, loss));
  for (std::size_t i = 0; i < b.size(); ++i) cmp->Add(db[i], CentralDifference(&b[i], h, loss));
}

// Element-wise layer y = f(x): dx for every entry. backward(y, dy, dx).
template <typename Forward, typename Backward>
GradientCheckRow ElementwiseCheck(const std::string& name, std::vector<double> x, double h, Forward&& forward,
                                  Backward&& backward, std::mt19937_64* rng) {
  const auto r = UniformValues(x.size(), -1.0, 1.0, rng);
  std::vector<double> y(x.size()), dx(x.size());
  auto loss = [&] {
    forward(x.data(), y.data(), x.size());
    return Readout(y.data(), r);
  };
  loss();
  backward(y.data(), r.data(), dx.data(), x.size());
  Comparison cmp;
  for (std::size_t i = 0; i < x.size(); ++i) cmp.Add(dx[i], CentralDifference(&x[i], h, loss));
  return cmp.Row(name);
}

// Rows of one check made of parts (e.g. one per seed): the worst errors, all entries.
void MergeRows(const GradientCheckRow& part, GradientCheckRow* row) {
  if (row->compared == 0) {
    *row = part;
    return;
  }
  row->max_abs_error = std::max(row->max_abs_error, part.max_abs_error);
  row->max_rel_error = std::max(row->max_rel_error, part.max_rel_error);
  row->floor = std::min(row->floor, part.floor);
  row->compared += part.compared;
}

// Values in [-3, 3] at least 0.01 from 0, where ELU's second derivative jumps.
std::vector<double> AwayFromZero(std::size_t n, std::mt19937_64* rng) {
  auto x = UniformValues(n, -3.0, 3.0, rng);
  for (auto& v : x)
    if (std::abs(v) < 0.01) v = v < 0 ? -0.5 : 0.5;
  return x;
}

}  // namespace

GradientCheckRow CheckConvStride1(const LayerCheckOptions& options) {
  std::mt19937_64 rng(options.seed);
  Comparison cmp;
  ConvCase(Conv2dShape::Make(2, 3, 7, 9, 4, 3, 1, Activation::kIdentity), &rng, &cmp);
  ConvCase(Conv2dShape::Make(1, 2, 6, 5, 3, 5, 1, Activation::kIdentity), &rng, &cmp);
  ConvCase(Conv2dShape::Make(2, 3, 4, 5, 2, 1, 1, Activation::kIdentity), &rng, &cmp);
  ConvCase(Conv2dShape::Make(1, 2, 5, 6, 3, 3, 1, Activation::kElu), &rng, &cmp);
  return cmp.Row("conv_s1");
}

GradientCheckRow CheckConvStride2(const LayerCheckOptions& options) {
  std::mt19937_64 rng(options.seed + 1);
  Comparison cmp;
  ConvCase(Conv2dShape::Make(2, 3, 7, 9, 4, 3, 2, Activation::kIdentity), &rng, &cmp);
  ConvCase(Conv2dShape::Make(1, 2, 8, 10, 3, 7, 2, Activation::kIdentity), &rng, &cmp);
  ConvCase(Conv2dShape::Make(1, 3, 9, 6, 2, 5, 2, Activation::kIdentity), &rng, &cmp);
  return cmp.Row("conv_s2");
}

GradientCheckRow CheckUpsample(const LayerCheckOptions& options) {
  std::mt19937_64 rng(options.seed + 2);
  const int planes = 2 * 3, h = 4, w = 5;
  auto x = UniformValues(static_cast<std::size_t>(planes) * h * w, -1.0, 1.0, &rng);
  const auto r = UniformValues(static_cast<std::size_t>(planes) * 4 * h * w, -1.0, 1.0, &rng);
  std::vector<double> y(r.size()), dx(x.size());
  auto loss = [&] {
    Upsample2xForward(x.data(), y.data(), planes, h, w);
    return Readout(y.data(), r);
  };
  Upsample2xBackward(r.data(), dx.data(), planes, h, w, false);
  Comparison cmp;
  for (std::size_t i = 0; i < x.size(); ++i) cmp.Add(dx[i], CentralDifference(&x[i], 1e-3, loss));
  return cmp.Row("upsample");
}

GradientCheckRow CheckConcat(const LayerCheckOptions& options) {
  std::mt19937_64 rng(options.seed + 3);
  const int batch = 2, plane = 3 * 4, ca = 2, cb = 3, cc = 1;
  auto a = UniformValues(static_cast<std::size_t>(batch) * ca * plane, -1.0, 1.0, &rng);
  auto b = UniformValues(static_cast<std::size_t>(batch) * cb * plane, -1.0, 1.0, &rng);
  auto c = UniformValues(static_cast<std::size_t>(batch) * cc * plane, -1.0, 1.0, &rng);
  const auto r = UniformValues(a.size() + b.size() + c.size(), -1.0, 1.0, &rng);
  std::vector<double> y(r.size());
  auto loss = [&] {
    const ConcatPart<const double> parts[3] = {{a.data(), ca}, {b.data(), cb}, {c.data(), cc}};
    ConcatForward(parts, 3, batch, plane, y.data());
    return Readout(y.data(), r);
  };
  Comparison cmp;
  // Once overwriting the part gradients, once adding to preset values.
  for (bool accumulate : {false, true}) {
    const double preset = accumulate ? 0.25 : -7.0;
    std::vector<double> da(a.size(), preset), db(b.size(), preset), dc(c.size(), preset);
    const ConcatPart<double> dparts[3] = {{da.data(), ca}, {db.data(), cb}, {dc.data(), cc}};
    ConcatBackward(r.data(), batch, plane, dparts, 3, accumulate);
    const double offset = accumulate ? preset : 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) cmp.Add(da[i] - offset, CentralDifference(&a[i], 1e-3, loss));
    for (std::size_t i = 0; i < b.size(); ++i) cmp.Add(db[i] - offset, CentralDifference(&b[i], 1e-3, loss));
    for (std::size_t i = 0; i < c.size(); ++i) cmp.Add(dc[i] - offset, CentralDifference(&c[i], 1e-3, loss));
  }
  return cmp.Row("concat");
}

// ELU's forward with the given backward, on inputs away from the kink.
template <typename Backward>
GradientCheckRow EluCheck(const std::string& name, const LayerCheckOptions& options, Backward&& backward) {
  std::mt19937_64 rng(options.seed + 4);
  return ElementwiseCheck(
      name, AwayFromZero(200, &rng), 1e-5, [](const double* x, double* y, std::size_t n) { EluForward(x, y, n); },
      backward, &rng);
}

GradientCheckRow CheckElu(const LayerCheckOptions& options) {
  return EluCheck("elu", options,
                  [](const double* y, const double* dy, double* dx, std::size_t n) { EluBackward(y, dy, dx, n); });
}

GradientCheckRow CheckSigmoid(const LayerCheckOptions& options) {
  std::mt19937_64 rng(options.seed + 5);
  GradientCheckRow row;
  for (double scale : {1.0, 0.3}) {
    GradientCheckRow part = ElementwiseCheck(
        "sigmoid", UniformValues(200, -5.0, 5.0, &rng), 1e-5,
        [scale](const double* x, double* y, std::size_t n) { SigmoidForward(x, y, n, scale); },
        [scale](const double* y, const double* dy, double* dx, std::size_t n) { SigmoidBackward(y, dy, dx, n, scale); },
        &rng);
    MergeRows(part, &row);
  }
  return row;
}

GradientCheckRow CheckScale(const LayerCheckOptions& options) {
  std::mt19937_64 rng(options.seed + 6);
  return ElementwiseCheck(
      "scale", UniformValues(100, -2.0, 2.0, &rng), 1e-3,
      [](const double* x, double* y, std::size_t n) { ScaleForward(x, y, n, 0.3); },
      [](const double*, const double* dy, double* dx, std::size_t n) { ScaleBackward(dy, dx, n, 0.3); }, &rng);
}

namespace {

GradientCheckRow CheckDepthNetSeed(const LayerCheckOptions& options, std::uint64_t seed) {
  std::mt19937_64 rng(seed + 7);
  DepthNet<double> net(DepthNetConfig::Tiny());
  net.parameters().InitGlorot(seed);
  // Biases start at 0 and would be checked only there: give them random values too.
  for (const auto& e : net.parameters().entries())
    if (e.fan_in == 0) {
      const auto v = UniformValues(e.count, -0.1, 0.1, &rng);
      std::copy(v.begin(), v.end(), net.parameters().values() + e.offset);
    }
  const int n = options.depthnet_batch, h = 128, w = 128;
  const auto input = UniformValues(static_cast<std::size_t>(n) * 3 * h * w, 0.0, 1.0, &rng);
  std::vector<std::vector<double>> r(kDisparityScales);
  auto loss = [&] {
    net.Forward(input.data(), n, h, w);
    long double total = 0.0L;
    for (int s = 0; s < kDisparityScales; ++s) total += Readout(net.disparity(s).data(), r[s]);
    return static_cast<double>(total);
  };
  net.Forward(input.data(), n, h, w);
  for (int s = 0; s < kDisparityScales; ++s) r[s] = UniformValues(net.disparity(s).count(), -1.0, 1.0, &rng);
  loss();
  net.parameters().ZeroGradients();
  for (int s = 0; s < kDisparityScales; ++s) std::copy(r[s].begin(), r[s].end(), net.disparity_gradient(s).data());
  net.Backward();
  Comparison cmp;
  for (const auto& e : net.parameters().entries()) {
    std::uniform_int_distribution<std::size_t> pick(0, e.count - 1);
    for (int k = 0; k < options.depthnet_entries_per_tensor; ++k) {
      const std::size_t i = e.offset + pick(rng);
      cmp.Add(net.parameters().gradients()[i], FourPointDifference(net.parameters().values() + i, options.depthnet_step, loss));
    }
  }
  return cmp.Row("depthnet");
}

}  // namespace

GradientCheckRow CheckDepthNet(const LayerCheckOptions& options) {
  GradientCheckRow row;
  for (int k = 0; k < options.depthnet_seeds; ++k) MergeRows(CheckDepthNetSeed(options, options.seed + 100 * k), &row);
  return row;
}

std::vector<GradientCheckRow> RunLayerNegativeControls(const LayerCheckOptions& options) {
  struct Control {
    BackwardFault fault;
    GradientCheckRow (*check)(const LayerCheckOptions&);
  };
  const Control controls[] = {{BackwardFault::kConv, CheckConvStride1}, {BackwardFault::kConv, CheckConvStride2},
                              {BackwardFault::kUpsample, CheckUpsample}, {BackwardFault::kConcat, CheckConcat},
                              {BackwardFault::kElu, CheckElu},           {BackwardFault::kSigmoid, CheckSigmoid},
                              {BackwardFault::kConv, CheckDepthNet}};
  LayerCheckOptions single_seed = options;
  single_seed.depthnet_seeds = 1;
  std::vector<GradientCheckRow> rows;
  for (const Control& c : controls) {
    const ScopedBackwardFault fault(c.fault);
    rows.push_back(c.check(single_seed));
    rows.back().name += "_faulty";
  }
  return rows;
}

}  // namespace zdepth::nn
