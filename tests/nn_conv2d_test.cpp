// The fast float convolution (every pass, every kernel path) against the reference loops
// evaluated in double on the same data; the reference itself is verified against finite
// differences in nn_layer_gradcheck_test.cpp.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "src/common/uniform_values.h"
#include "src/nn/conv2d.h"
#include "src/nn/conv2d_gemm.h"
#include "src/nn/conv2d_reference.h"
#include "src/nn/conv_blocked.h"
#include "src/nn/conv_kernel_choice.h"
#include "tests/conv_layout_scope.h"
#include "tests/linear_finite_differences.h"
#include "tests/scaled_error.h"

namespace zdepth::nn {
namespace {

std::vector<double> RandomValues(std::size_t n, std::mt19937* rng, double lo = -1.0, double hi = 1.0) {
  return UniformValues(n, lo, hi, rng);
}

struct Case {
  int batch, ci, h, w, co, k, stride;
  Activation act;
  bool accumulate;
};

// The float implementation under test: the production dispatch (the vector kernels of the
// active layout where the build has them, else im2col + GEMM) or the GEMM path itself, which
// is tested everywhere.
struct FloatConv {
  void (*forward)(const Conv2dShape&, const float*, const float*, const float*, float*, ConvWorkspace*);
  void (*backward)(const Conv2dShape&, const float*, const float*, const float*, float*, float*, bool, float*, float*,
                   ConvWorkspace*);
};
const FloatConv kProduction{&Conv2dForward<float>, &Conv2dBackward<float>};
const FloatConv kGemm{&Conv2dForwardGemm, &Conv2dBackwardGemm};

void CheckCase(const Case& c, const FloatConv& impl = kProduction) {
  const Conv2dShape s = Conv2dShape::Make(c.batch, c.ci, c.h, c.w, c.co, c.k, c.stride, c.act,
                                          c.act == Activation::kSigmoid ? 0.3 : 1.0);
  SCOPED_TRACE(s.ToString());
  std::mt19937 rng(1234 + c.w * 7 + c.k);
  const auto in = RandomValues(s.in_count(), &rng);
  const auto w = RandomValues(s.weight_count(), &rng, -0.3, 0.3);
  const auto b = RandomValues(s.out_channels, &rng, -0.2, 0.2);
  const auto dout = RandomValues(s.out_count(), &rng);
  const auto din0 = RandomValues(s.in_count(), &rng);

  std::vector<double> out_ref(s.out_count());
  Conv2dForwardReference(s, in.data(), w.data(), b.data(), out_ref.data());
  std::vector<double> g_ref = dout, din_ref = din0, dw_ref(s.weight_count(), 0.5), db_ref(s.out_channels, 0.25);
  Conv2dBackwardReference(s, in.data(), w.data(), out_ref.data(), g_ref.data(), din_ref.data(), c.accumulate,
                          dw_ref.data(), db_ref.data());

  ConvWorkspace ws;
  const auto inf = ToFloat(in), wf = ToFloat(w), bf = ToFloat(b);
  std::vector<float> out(s.out_count());
  impl.forward(s, inf.data(), wf.data(), bf.data(), out.data(), &ws);
  EXPECT_LT(ScaledError(out, out_ref), 2e-6);
  std::vector<float> g = ToFloat(dout), din = ToFloat(din0), dw(s.weight_count(), 0.5f), db(s.out_channels, 0.25f);
  // The backward pass sees the float forward output, as in training.
  impl.backward(s, inf.data(), wf.data(), out.data(), g.data(), din.data(), c.accumulate, dw.data(), db.data(), &ws);
  EXPECT_LT(ScaledError(g, g_ref), 2e-6) << "dL/dpre";
  EXPECT_LT(ScaledError(din, din_ref), 2e-6) << "dL/din";
  EXPECT_LT(ScaledError(dw, dw_ref), 2e-6) << "dL/dW";
  EXPECT_LT(ScaledError(db, db_ref), 2e-6) << "dL/db";
}

TEST(Conv2dFast, MatchesTheReferenceOnTheDirectRowPath) {
  // Output widths >= 32: rows read in place (16- and 64-column register tiles).
  const Case cases[] = {
      {2, 3, 9, 70, 5, 3, 1, Activation::kElu, false},     {1, 7, 6, 64, 13, 5, 1, Activation::kIdentity, true},
      {2, 4, 11, 67, 6, 7, 2, Activation::kElu, false},     {1, 5, 8, 130, 3, 3, 2, Activation::kSigmoid, true},
      {1, 2, 5, 33, 2, 1, 1, Activation::kIdentity, false}, {1, 9, 4, 96, 17, 3, 1, Activation::kElu, true},
      {1, 3, 7, 71, 1, 5, 2, Activation::kSigmoid, false},
  };
  for (const Case& c : cases) CheckCase(c);
}

TEST(Conv2dFast, MatchesTheReferenceOnTheIm2colPath) {
  // Output widths < 32: im2col with the batch's pixels side by side.
  const Case cases[] = {
      {3, 6, 5, 7, 14, 3, 1, Activation::kElu, false},     {2, 5, 9, 13, 3, 5, 2, Activation::kIdentity, true},
      {1, 40, 4, 8, 29, 3, 1, Activation::kSigmoid, true}, {4, 3, 2, 2, 7, 3, 2, Activation::kElu, false},
      {1, 2, 3, 5, 2, 7, 1, Activation::kIdentity, false}, {2, 30, 8, 16, 25, 3, 1, Activation::kElu, true},
  };
  for (const Case& c : cases) CheckCase(c);
}

TEST(Conv2dFast, LongReductionsAreSummedInChunks) {
  // Ci k^2 > 256 taps: the reduction is split into chunks that accumulate into the output.
  const Case cases[] = {
      {1, 70, 5, 40, 7, 3, 1, Activation::kElu, false},
      {1, 600, 2, 4, 13, 3, 1, Activation::kIdentity, false},
      {2, 40, 9, 66, 5, 3, 2, Activation::kIdentity, true},
  };
  for (const Case& c : cases) CheckCase(c);
}

TEST(Conv2dGemm, MatchesTheReferenceOnEveryShapeClass) {
  // Stride 1 and 2, kernels 1 to 7, widths below and above the kernels' 32-column switch,
  // a reduction of 5400 taps, accumulated and overwritten din.
  const Case cases[] = {
      {2, 3, 9, 70, 5, 3, 1, Activation::kElu, false},     {2, 4, 11, 67, 6, 7, 2, Activation::kElu, false},
      {1, 5, 8, 130, 3, 3, 2, Activation::kSigmoid, true}, {1, 2, 5, 33, 2, 1, 1, Activation::kIdentity, false},
      {3, 6, 5, 7, 14, 3, 1, Activation::kElu, false},     {2, 5, 9, 13, 3, 5, 2, Activation::kIdentity, true},
      {4, 3, 2, 2, 7, 3, 2, Activation::kElu, false},      {1, 2, 3, 5, 2, 7, 1, Activation::kIdentity, false},
      {1, 600, 2, 4, 13, 3, 1, Activation::kIdentity, false}, {2, 40, 9, 66, 5, 3, 2, Activation::kIdentity, true},
      // More than one block of every GEMM loop: Co > 96 rows, Ci k^2 > 256, Ho Wo > 1024.
      {1, 40, 34, 36, 130, 3, 1, Activation::kElu, true},   {2, 64, 16, 34, 100, 3, 2, Activation::kSigmoid, false},
  };
  for (const Case& c : cases) CheckCase(c, kGemm);
}

TEST(Conv2dGemm, WithoutAnInputGradientLeavesTheOthersIntact) {
  // din == nullptr (a first layer): dW and db must still match the reference.
  const Conv2dShape s = Conv2dShape::Make(2, 3, 8, 20, 4, 3, 2, Activation::kElu);
  std::mt19937 rng(9);
  const auto in = RandomValues(s.in_count(), &rng);
  const auto w = RandomValues(s.weight_count(), &rng, -0.3, 0.3);
  const auto b = RandomValues(s.out_channels, &rng, -0.2, 0.2);
  const auto dout = RandomValues(s.out_count(), &rng);
  std::vector<double> out_ref(s.out_count()), g_ref = dout, dw_ref(s.weight_count()), db_ref(s.out_channels);
  Conv2dForwardReference(s, in.data(), w.data(), b.data(), out_ref.data());
  Conv2dBackwardReference(s, in.data(), w.data(), out_ref.data(), g_ref.data(), static_cast<double*>(nullptr), false,
                          dw_ref.data(), db_ref.data());
  ConvWorkspace ws;
  const auto inf = ToFloat(in), wf = ToFloat(w), bf = ToFloat(b);
  std::vector<float> out(s.out_count()), g = ToFloat(dout), dw(s.weight_count()), db(s.out_channels);
  Conv2dForwardGemm(s, inf.data(), wf.data(), bf.data(), out.data(), &ws);
  Conv2dBackwardGemm(s, inf.data(), wf.data(), out.data(), g.data(), nullptr, false, dw.data(), db.data(), &ws);
  EXPECT_LT(ScaledError(dw, dw_ref), 2e-6);
  EXPECT_LT(ScaledError(db, db_ref), 2e-6);
}

TEST(Conv2dFast, ResultsDoNotDependOnTheThreadCount) {
  const Conv2dShape s = Conv2dShape::Make(2, 8, 16, 64, 12, 3, 1, Activation::kElu);
  std::mt19937 rng(5);
  const auto in = ToFloat(RandomValues(s.in_count(), &rng));
  const auto w = ToFloat(RandomValues(s.weight_count(), &rng, -0.3, 0.3));
  const std::vector<float> b(s.out_channels, 0.1f);
  auto run = [&](int threads, std::vector<float>* dw) {
    omp_set_num_threads(threads);
    ConvWorkspace ws;
    std::vector<float> out(s.out_count()), g(s.out_count(), 0.01f), din(s.in_count()), db(s.out_channels);
    dw->assign(s.weight_count(), 0.0f);
    Conv2dForward(s, in.data(), w.data(), b.data(), out.data(), &ws);
    Conv2dBackward(s, in.data(), w.data(), out.data(), g.data(), din.data(), false, dw->data(), db.data(), &ws);
    out.insert(out.end(), din.begin(), din.end());
    return out;
  };
  std::vector<float> dw1, dw2;
  const auto a = run(1, &dw1), b2 = run(2, &dw2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(a, b2);
  EXPECT_EQ(dw1, dw2);
}

// Runs body under each kernel layout (conv2d.h, ConvLayout; on AVX-512 the row kernels are
// 16 lanes wide, the blocked layout 8), restoring the default after.
template <typename Body>
void ForEachConvLayout(Body&& body) {
  for (const ConvLayout layout : {ConvLayout::kRows, ConvLayout::kBlocked}) {
    SCOPED_TRACE(ConvLayoutName(layout));
    const ConvLayoutScope scope(layout);
    body();
  }
}

TEST(Conv2dFast, TheLayoutDecidesTheRouting) {
  // upconv1's shape at 512 x 256: fused with its upsampling only in the blocked layout.
  const Conv2dShape upconv1 = Conv2dShape::Make(1, 32, 256, 512, 16, 3, 1, Activation::kElu);
  const ConvLayoutScope blocked(ConvLayout::kBlocked);
  EXPECT_EQ(ActiveConvLayout(), ConvLayout::kBlocked);
  EXPECT_EQ(Conv2dUpsampledFused(upconv1), Conv2dUpsampledAvailable(upconv1));
  {
    const ConvLayoutScope rows(ConvLayout::kRows);
    EXPECT_EQ(ActiveConvLayout(), ConvLayout::kRows);
    EXPECT_FALSE(Conv2dUpsampledFused(upconv1));
  }
  EXPECT_EQ(ActiveConvLayout(), ConvLayout::kBlocked);  // the inner scope restored what it found
  EXPECT_STREQ(ConvLayoutName(ConvLayout::kRows), "rows");
  EXPECT_STREQ(ConvLayoutName(ConvLayout::kBlocked), "blocked");
}

TEST(Conv2dFast, MatchesTheReferenceOnEveryRoutingOfThePasses) {
  // In the blocked layout the layers of 32..128 output columns with >= 16 output channels run
  // dW and din (and the forward up to 64 columns) as im2col + GEMM, the others on the row
  // kernels; shapes on both sides of each bound, stride 1 and 2 (in the row layout all are
  // row kernels). Every case runs under both layouts.
  const Case cases[] = {
      {2, 5, 6, 32, 16, 3, 1, Activation::kElu, false},     {1, 6, 5, 31, 16, 3, 1, Activation::kElu, true},
      {1, 4, 4, 64, 20, 5, 1, Activation::kIdentity, true}, {2, 3, 5, 65, 16, 3, 1, Activation::kElu, false},
      {1, 6, 4, 128, 17, 3, 1, Activation::kSigmoid, false}, {1, 5, 3, 129, 18, 3, 1, Activation::kElu, true},
      {1, 7, 6, 128, 15, 3, 1, Activation::kElu, false},    {2, 4, 8, 128, 24, 5, 2, Activation::kElu, true},
      {1, 3, 7, 257, 16, 7, 2, Activation::kIdentity, false},
      // Fewer than 32 input channels on rows of > 128 columns ({1, 5, 3, 129, ...} above and
      // the enc1a-like 3 -> 16 7x7 stride 2): the blocked forward, the row kernels' backward.
      // The channel-blocked layout: forward from 32 columns, dL/din from 64, >= 32 input and
      // >= 16 output channels (channel counts off the 8-blocks, widths off the 12-column step).
      {1, 33, 4, 32, 20, 3, 1, Activation::kElu, false},    {2, 40, 3, 64, 16, 3, 1, Activation::kElu, true},
      {1, 32, 5, 70, 17, 5, 1, Activation::kIdentity, false}, {1, 36, 4, 31, 24, 3, 1, Activation::kElu, true},
      {1, 32, 9, 40, 33, 5, 1, Activation::kSigmoid, true},  {2, 32, 9, 70, 24, 5, 2, Activation::kElu, false},
      {1, 40, 6, 63, 16, 3, 2, Activation::kIdentity, true},
      // 3x3 stride 1, even sizes, >= 32 channels on both sides, >= 32 tiles: Winograd
      // forward and din.
      {2, 32, 8, 32, 32, 3, 1, Activation::kElu, true},     {1, 35, 8, 64, 33, 3, 1, Activation::kSigmoid, false},
  };
  ForEachConvLayout([&] {
    for (const Case& c : cases) CheckCase(c);
  });
}

// A case's inputs for the blocked passes (float), and the double reference's results for
// g = dL/dpre (identity activation): out, din (over din0, added to if c.accumulate) and dW
// (added to dw_start).
struct BlockedCase {
  Conv2dShape s;
  std::vector<double> din0, out_ref, din_ref, dw_ref;
  std::vector<float> in, w, b, g;
};

BlockedCase MakeBlockedCase(const Case& c, unsigned seed, double dw_start) {
  BlockedCase r{Conv2dShape::Make(c.batch, c.ci, c.h, c.w, c.co, c.k, c.stride, c.act,
                                  c.act == Activation::kSigmoid ? 0.3 : 1.0), {}, {}, {}, {}, {}, {}, {}, {}};
  const Conv2dShape& s = r.s;
  std::mt19937 rng(seed);
  const auto in = RandomValues(s.in_count(), &rng);
  const auto w = RandomValues(s.weight_count(), &rng, -0.3, 0.3);
  const auto b = RandomValues(s.out_channels, &rng, -0.2, 0.2);
  const auto g = RandomValues(s.out_count(), &rng);
  r.din0 = RandomValues(s.in_count(), &rng);
  r.out_ref.resize(s.out_count());
  Conv2dForwardReference(s, in.data(), w.data(), b.data(), r.out_ref.data());
  Conv2dShape linear = s;
  linear.activation = Activation::kIdentity;
  std::vector<double> g_ref = g, db(s.out_channels);
  r.din_ref = r.din0;
  r.dw_ref.assign(s.weight_count(), dw_start);
  Conv2dBackwardReference(linear, in.data(), w.data(), r.out_ref.data(), g_ref.data(), r.din_ref.data(), c.accumulate,
                          r.dw_ref.data(), db.data());
  r.in = ToFloat(in);
  r.w = ToFloat(w);
  r.b = ToFloat(b);
  r.g = ToFloat(g);
  return r;
}

// The blocked passes of one vector width (conv_blocked.h: lanes8, lanes16), for the typed tests.
template <bool kWide>
struct BlockedPasses {
  static constexpr int kLanes = kWide ? 16 : 8;
  static bool Built() {
#if defined(__AVX2__) && defined(__FMA__) && defined(__AVX512F__)
    return true;
#elif defined(__AVX2__) && defined(__FMA__)
    return !kWide;
#else
    return false;
#endif
  }
  static constexpr auto Available = kWide ? &lanes16::BlockedConvAvailable : &lanes8::BlockedConvAvailable;
  static constexpr auto UsesWinograd = kWide ? &lanes16::BlockedConvUsesWinograd : &lanes8::BlockedConvUsesWinograd;
  static constexpr auto Forward = kWide ? &lanes16::BlockedConvForward : &lanes8::BlockedConvForward;
  static constexpr auto WeightGradient =
      kWide ? &lanes16::BlockedConvWeightGradient : &lanes8::BlockedConvWeightGradient;
  static constexpr auto InputGradient = kWide ? &lanes16::BlockedConvInputGradient : &lanes8::BlockedConvInputGradient;
  static constexpr auto InputGradientStride2 =
      kWide ? &lanes16::BlockedConvInputGradientStride2 : &lanes8::BlockedConvInputGradientStride2;
  static constexpr auto Backward = kWide ? &lanes16::BlockedConvBackward : &lanes8::BlockedConvBackward;
};

template <typename P>
class Conv2dBlocked : public ::testing::Test {};
struct BlockedPassNames {
  template <typename P>
  static std::string GetName(int) {
    return std::is_same_v<P, BlockedPasses<true>> ? "lanes16" : "lanes8";
  }
};
using BlockWidths = ::testing::Types<BlockedPasses<false>, BlockedPasses<true>>;
TYPED_TEST_SUITE(Conv2dBlocked, BlockWidths, BlockedPassNames);

TYPED_TEST(Conv2dBlocked, MatchesTheReferenceOnAwkwardShapes) {
  // The blocked passes called directly: channels not multiples of the block (padded blocks),
  // row tails narrower than a tile, every tile group (4, 2, 1 output blocks), k 1 to 7,
  // reductions in several chunks, dL/din overwritten and accumulated.
  using P = TypeParam;
  ASSERT_EQ(P::Available(Conv2dShape::Make(1, 3, 5, 5, 3, 3, 1)), P::Built());
  if (!P::Built()) return;  // the build has no such kernels: nothing else to check
  EXPECT_FALSE(P::Available(Conv2dShape::Make(1, 3, 6, 6, 3, 4, 1)));  // even kernel
  const Case cases[] = {
      {2, 3, 5, 7, 5, 3, 1, Activation::kElu, false},      {1, 9, 6, 13, 56, 3, 1, Activation::kIdentity, true},
      {1, 17, 4, 25, 48, 1, 1, Activation::kSigmoid, false}, {2, 8, 7, 12, 8, 5, 1, Activation::kElu, true},
      {1, 5, 9, 11, 24, 7, 1, Activation::kIdentity, false},
      // 7x7 over > 3 input blocks: the reduction in chunks of input blocks (forward, then din).
      {1, 40, 5, 20, 24, 7, 1, Activation::kElu, true},    {1, 20, 6, 14, 44, 7, 1, Activation::kIdentity, false},
      // Stride 2 (forward, dW, dL/din by parity phases), odd and even sizes, k 1 to 7.
      {2, 9, 7, 27, 40, 3, 2, Activation::kElu, false},    {1, 6, 8, 30, 16, 5, 2, Activation::kIdentity, true},
      {1, 3, 9, 17, 8, 7, 2, Activation::kSigmoid, false}, {1, 10, 6, 9, 12, 1, 2, Activation::kIdentity, true},
      {1, 20, 10, 22, 36, 7, 2, Activation::kElu, true},
      // >= 16 dW items (no row split), a last input block holding 1 channel (41: on 8 lanes;
      // 97: on both, 16 lanes 7 input blocks x 3 items of 7 output blocks); rows of > 128.
      {1, 41, 4, 18, 56, 3, 1, Activation::kElu, true},    {1, 97, 3, 10, 112, 3, 1, Activation::kElu, false},
      {1, 3, 3, 141, 16, 3, 1, Activation::kIdentity, false},
      // Rows of whole tiles and a tail on the wide tiles of AVX-512VL builds (24 accumulators:
      // 24 pixels of 1 output block, 12 of 2, 6 of 4; on 16 lanes 16 and 32 channels are 1 and 2
      // blocks, and the 4-block tiles are the 56-channel cases above).
      {1, 12, 3, 53, 8, 3, 1, Activation::kElu, true},     {1, 16, 4, 31, 16, 5, 1, Activation::kIdentity, false},
      {2, 10, 3, 15, 32, 3, 1, Activation::kElu, false},
  };
  for (const Case& c : cases) {
    // dW accumulated into 0.5, against the reference's.
    const BlockedCase r = MakeBlockedCase(c, 99 + c.w, 0.5);
    const Conv2dShape& s = r.s;
    SCOPED_TRACE(s.ToString());
    const auto &inf = r.in, &wf = r.w, &bf = r.b, &gf = r.g;
    const auto &out_ref = r.out_ref, &din_ref = r.din_ref, &dw_ref = r.dw_ref, &din0 = r.din0;
    ConvWorkspace ws;
    std::vector<float> out(s.out_count()), din = ToFloat(din0);
    P::Forward(s, inf.data(), wf.data(), bf.data(), out.data(), &ws, 0, BlockedAlgorithm::kAuto);
    EXPECT_LT(ScaledError(out, out_ref), 2e-6);
    std::vector<float> dwf(s.weight_count(), 0.5f);
    P::WeightGradient(s, inf.data(), gf.data(), dwf.data(), &ws, BlockedAlgorithm::kAuto);
    EXPECT_LT(ScaledError(dwf, dw_ref), 2e-6) << "dL/dW";
    if (s.stride == 2) {
      P::InputGradientStride2(s, wf.data(), gf.data(), din.data(), c.accumulate, &ws);
      EXPECT_LT(ScaledError(din, din_ref), 2e-6) << "stride-2 dL/din";
      continue;
    }
    P::InputGradient(s, wf.data(), gf.data(), din.data(), c.accumulate, &ws, 0, BlockedAlgorithm::kAuto);
    EXPECT_LT(ScaledError(din, din_ref), 2e-6);
    // Both at once, g copied once.
    std::vector<float> din_both = ToFloat(din0), dw_both(s.weight_count(), 0.5f);
    P::Backward(s, inf.data(), wf.data(), gf.data(), din_both.data(), c.accumulate, dw_both.data(), &ws, 0,
                BlockedAlgorithm::kAuto, BlockedAlgorithm::kAuto);
    EXPECT_LT(ScaledError(din_both, din_ref), 2e-6) << "BlockedConvBackward dL/din";
    EXPECT_LT(ScaledError(dw_both, dw_ref), 2e-6) << "BlockedConvBackward dL/dW";
  }
}

TYPED_TEST(Conv2dBlocked, WinogradMatchesTheReferenceInEveryBanding) {
  // F(2x2, 3x3) on 3x3 stride-1 layers with even sizes: channels off the blocks (33: a last
  // block of 1 channel on either width), tile rows crossing images, and bands of the default
  // size, one tile row, and a few rows with a partial last band. The banding only regroups
  // tile rows, so every banding must give the same floats. dW too (F(3x3, 2x2)), with dL/din
  // and alone.
  // The routing bounds: a thin side or few tiles keep the direct kernel.
  using P = TypeParam;
  ASSERT_EQ(P::Available(Conv2dShape::Make(1, 32, 4, 4, 32, 3, 1)), P::Built());
  if (!P::Built()) return;
  EXPECT_FALSE(P::UsesWinograd(Conv2dShape::Make(1, 32, 16, 32, 16, 3, 1), false));  // 16 outputs
  EXPECT_FALSE(P::UsesWinograd(Conv2dShape::Make(1, 32, 16, 32, 16, 3, 1), true));   // din: 16 inputs
  EXPECT_FALSE(P::UsesWinograd(Conv2dShape::Make(1, 512, 6, 16, 512, 3, 1), false)); // 24 tiles
  EXPECT_TRUE(P::UsesWinograd(Conv2dShape::Make(1, 512, 8, 16, 512, 3, 1), false));  // 32 tiles
  EXPECT_FALSE(P::UsesWinograd(Conv2dShape::Make(4, 64, 8, 17, 64, 3, 1), false));   // odd width
  EXPECT_TRUE(P::UsesWinograd(Conv2dShape::Make(4, 64, 8, 16, 64, 5, 1), false));    // 5x5
  EXPECT_TRUE(P::UsesWinograd(Conv2dShape::Make(4, 32, 8, 16, 32, 7, 1), true));     // 7x7 din
  EXPECT_FALSE(P::UsesWinograd(Conv2dShape::Make(4, 32, 8, 16, 32, 7, 2), false));   // stride 2
  EXPECT_FALSE(P::UsesWinograd(Conv2dShape::Make(4, 32, 8, 16, 32, 1, 1), false));   // 1x1
  const Case cases[] = {
      {2, 33, 8, 32, 40, 3, 1, Activation::kElu, true},
      {1, 32, 16, 34, 35, 3, 1, Activation::kIdentity, false},
      {3, 48, 6, 30, 32, 3, 1, Activation::kSigmoid, true},
      // 5x5 and 7x7 as 2 x 2 and 3 x 3 sub-kernels: a tile grid larger than the outputs',
      // bands within an image with their halo rows.
      {2, 40, 12, 26, 33, 5, 1, Activation::kElu, false},
      {2, 32, 10, 28, 48, 7, 1, Activation::kIdentity, true},
      // 32 to 127 tiles: Winograd forward and din, the direct dW.
      {1, 40, 8, 16, 32, 3, 1, Activation::kElu, true},
      // >= 256 tiles: the Winograd dW also on AVX-512VL builds (below 256 they take the direct
      // dW), 3x3 and 7x7.
      {2, 32, 16, 34, 40, 3, 1, Activation::kElu, true},
      {2, 32, 16, 32, 32, 7, 1, Activation::kIdentity, false},
  };
  for (const Case& c : cases) {
    const BlockedCase r = MakeBlockedCase(c, 7 + c.w, 0.0);
    const Conv2dShape& s = r.s;
    SCOPED_TRACE(s.ToString());
    ASSERT_TRUE(P::UsesWinograd(s, false));
    ASSERT_TRUE(P::UsesWinograd(s, true));
    const auto &inf = r.in, &wf = r.w, &bf = r.b, &gf = r.g;
    const auto &out_ref = r.out_ref, &din_ref = r.din_ref, &dw_ref = r.dw_ref, &din0 = r.din0;
    // One tile row holds 16 x max(input, output blocks) x W/2 x (lanes) floats.
    const std::size_t row_floats = 16 * static_cast<std::size_t>((std::max(c.ci, c.co) + P::kLanes - 1) / P::kLanes) *
                                   (c.w / 2) * P::kLanes;
    std::vector<float> out_first, din_first;
    for (const std::size_t band : {std::size_t{0}, std::size_t{1}, 2 * row_floats + 5}) {
      SCOPED_TRACE("band floats " + std::to_string(band));
      ConvWorkspace ws;
      std::vector<float> out(s.out_count()), din = ToFloat(din0), din_both = ToFloat(din0);
      std::vector<float> dw(s.weight_count(), 0.0f);
      P::Forward(s, inf.data(), wf.data(), bf.data(), out.data(), &ws, band, BlockedAlgorithm::kAuto);
      EXPECT_LT(ScaledError(out, out_ref), 2e-6);
      P::InputGradient(s, wf.data(), gf.data(), din.data(), c.accumulate, &ws, band, BlockedAlgorithm::kAuto);
      EXPECT_LT(ScaledError(din, din_ref), 2e-6) << "dL/din";
      P::Backward(s, inf.data(), wf.data(), gf.data(), din_both.data(), c.accumulate, dw.data(), &ws, band,
                  BlockedAlgorithm::kAuto, BlockedAlgorithm::kAuto);
      EXPECT_LT(ScaledError(din_both, din_ref), 2e-6) << "BlockedConvBackward dL/din";
      EXPECT_LT(ScaledError(dw, dw_ref), 2e-6) << "BlockedConvBackward dL/dW";
      std::vector<float> dw_alone(s.weight_count(), 0.0f);
      P::WeightGradient(s, inf.data(), gf.data(), dw_alone.data(), &ws, BlockedAlgorithm::kAuto);
      EXPECT_LT(ScaledError(dw_alone, dw_ref), 2e-6) << "BlockedConvWeightGradient";
      if (out_first.empty()) {
        out_first = out;
        din_first = din;
      } else {
        EXPECT_EQ(out, out_first);
        EXPECT_EQ(din, din_first);
      }
    }
  }
}

// dL/dW and dL/din of the float production kernels against central differences of the float
// forward itself, for L = sum(r * out) with identity activation: L is linear in W and in the
// input, so the differences are exact up to float rounding and a 0.1 % error stands out.
// Returns the largest |analytic - difference| / max |difference| over the probed entries.
double FiniteDifferenceError(const Conv2dShape& s, double analytic_factor) {
  std::mt19937 rng(77 + s.out_width());
  const auto in = ToFloat(RandomValues(s.in_count(), &rng));
  auto w = ToFloat(RandomValues(s.weight_count(), &rng, -0.3, 0.3));
  const auto b = ToFloat(RandomValues(s.out_channels, &rng, -0.2, 0.2));
  const auto r = ToFloat(RandomValues(s.out_count(), &rng));
  ConvWorkspace ws;
  std::vector<float> out(s.out_count());
  auto loss = [&](const std::vector<float>& input, const std::vector<float>& weight) {
    Conv2dForward(s, input.data(), weight.data(), b.data(), out.data(), &ws);
    double sum = 0.0;
    for (std::size_t i = 0; i < out.size(); ++i) sum += static_cast<double>(r[i]) * out[i];
    return sum;
  };
  loss(in, w);
  std::vector<float> g = r, din(s.in_count()), dw(s.weight_count(), 0.0f), db(s.out_channels, 0.0f);
  Conv2dBackward(s, in.data(), w.data(), out.data(), g.data(), din.data(), false, dw.data(), db.data(), &ws);
  return LinearFiniteDifferenceError(loss, in, w, din, dw, analytic_factor, &rng);
}

const Conv2dShape kDifferenceShapes[] = {
    Conv2dShape::Make(2, 6, 5, 64, 16, 3, 1),   // blocked layout: GEMM forward, dW and din
    Conv2dShape::Make(1, 5, 6, 96, 20, 3, 2),   // blocked layout: row forward, GEMM dW and din, stride 2
    Conv2dShape::Make(2, 4, 4, 144, 16, 5, 1),  // row kernels for every pass
    Conv2dShape::Make(1, 3, 6, 150, 8, 7, 2),   // row kernels, stride 2 phases
    Conv2dShape::Make(3, 12, 3, 6, 20, 3, 1),   // im2col row kernels (coarse layer)
    Conv2dShape::Make(1, 32, 4, 64, 16, 3, 1),  // blocked layout: forward and din, GEMM dW
    Conv2dShape::Make(1, 32, 5, 66, 16, 3, 2),  // blocked layout: stride-2 forward
    Conv2dShape::Make(2, 32, 8, 32, 40, 3, 1),  // blocked layout: Winograd forward and din, blocked dW
    Conv2dShape::Make(1, 32, 16, 32, 32, 7, 1), // blocked layout: 7x7 Winograd, every pass (3 x 3 sub-kernels)
};

TEST(Conv2dFast, GradientsMatchFiniteDifferencesOfTheFloatForward) {
  ForEachConvLayout([] {
    for (const Conv2dShape& s : kDifferenceShapes) {
      SCOPED_TRACE(s.ToString());
      EXPECT_LT(FiniteDifferenceError(s, 1.0), 1e-5);  // measured 1.7e-7 to 1.7e-6
    }
  });
}

TEST(Conv2dFast, FiniteDifferencesRejectAGradientOffByATenthOfAPercent) {
  // Negative control: the same check must catch analytic gradients scaled by 1.001.
  ForEachConvLayout([] {
    for (const Conv2dShape& s : kDifferenceShapes) {
      SCOPED_TRACE(s.ToString());
      EXPECT_GT(FiniteDifferenceError(s, 1.001), 5e-4);  // measured 1e-3
    }
  });
}

// Each kernel the measured choice may take (conv_kernel_choice.h, ConvKernelCandidates), every
// pass forced to it wherever it applies: the same finite-difference check, and its control.
// This is where the 16-lane blocked kernels (lanes16) get theirs.
template <typename Check>
void ForEachCandidateKernel(const Conv2dShape& s, Check&& check) {
  const ConvKernel kernels[] = {ConvKernel::kBlocked,  ConvKernel::kWinograd, ConvKernel::kBlocked16,
                                ConvKernel::kWinograd16, ConvKernel::kGemm,   ConvKernel::kRowsDirect,
                                ConvKernel::kRowsIm2col};
  for (ConvKernel kernel : kernels) {
    bool applies = false;
    for (ConvPass pass : {ConvPass::kForward, ConvPass::kWeightGradient, ConvPass::kInputGradient}) {
      const std::vector<ConvKernel> c = ConvKernelCandidates(s, pass);
      applies = applies || std::find(c.begin(), c.end(), kernel) != c.end();
      ForceConvKernel(pass, kernel);  // ignored for the passes it does not apply to
    }
    if (applies) {
      SCOPED_TRACE(std::string("kernel ") + ConvKernelName(kernel));
      check();
    }
    for (ConvPass pass : {ConvPass::kForward, ConvPass::kWeightGradient, ConvPass::kInputGradient})
      ForceConvKernel(pass, std::nullopt);
  }
}

TEST(Conv2dFast, EveryCandidateKernelMatchesFiniteDifferencesAndFailsTheControl) {
  int checked = 0;
  for (const Conv2dShape& s : kDifferenceShapes) {
    SCOPED_TRACE(s.ToString());
    ForEachCandidateKernel(s, [&] {
      EXPECT_LT(FiniteDifferenceError(s, 1.0), 1e-5);
      EXPECT_GT(FiniteDifferenceError(s, 1.001), 5e-4);
      ++checked;
    });
  }
#if defined(__AVX2__) && defined(__FMA__)
  EXPECT_GE(checked, 3 * static_cast<int>(std::size(kDifferenceShapes)));
#else
  EXPECT_EQ(checked, static_cast<int>(std::size(kDifferenceShapes)));  // im2col + GEMM only
#endif
}

TEST(Conv2dShape, RejectsBadShapesWithAMessage) {
  Conv2dShape s = Conv2dShape::Make(1, 3, 8, 8, 4, 3, 3);
  try {
    s.Validate();
    FAIL() << "stride 3 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stride"), std::string::npos);
  }
  s.stride = 1;
  s.in_channels = 0;
  EXPECT_THROW(s.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth::nn
