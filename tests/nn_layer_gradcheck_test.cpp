// Every layer's backward pass and DepthNet end to end against central finite differences
// (double precision), through the same functions experiments/gradcheck prints.

#include "src/nn/layer_gradcheck.h"

#include <cstdio>
#include <vector>

#include "src/nn/backward_fault.h"

#include <gtest/gtest.h>

namespace zdepth::nn {
namespace {

void ExpectPasses(const GradientCheckRow& row) {
  EXPECT_TRUE(row.passed()) << row.name << ": max rel " << row.max_rel_error << " (abs " << row.max_abs_error
                            << ", floor " << row.floor << ") over " << row.compared << " entries";
  EXPECT_GT(row.compared, 0u);
  std::printf("%-10s max_abs %.3e  max_rel %.3e  floor %.3e  n %zu\n", row.name.c_str(), row.max_abs_error,
              row.max_rel_error, row.floor, row.compared);
}

TEST(LayerGradcheck, ConvolutionStride1) { ExpectPasses(CheckConvStride1({})); }
TEST(LayerGradcheck, ConvolutionStride2) { ExpectPasses(CheckConvStride2({})); }
TEST(LayerGradcheck, Upsample) { ExpectPasses(CheckUpsample({})); }
TEST(LayerGradcheck, Concat) { ExpectPasses(CheckConcat({})); }
TEST(LayerGradcheck, Elu) { ExpectPasses(CheckElu({})); }
TEST(LayerGradcheck, Sigmoid) { ExpectPasses(CheckSigmoid({})); }
TEST(LayerGradcheck, Scale) { ExpectPasses(CheckScale({})); }
TEST(LayerGradcheck, DepthNetEndToEnd) { ExpectPasses(CheckDepthNet({})); }

// Each layer's production backward with a 0.1 % fault (backward_fault.h) fails its own check,
// and the end-to-end DepthNet check sees a fault in its convolutions.
TEST(LayerGradcheck, AFaultInEachProductionBackwardIsCaught) {
  const std::vector<GradientCheckRow> rows = RunLayerNegativeControls({});
  ASSERT_EQ(rows.size(), 7u);
  for (const GradientCheckRow& row : rows) {
    EXPECT_FALSE(row.passed()) << row.name;
    EXPECT_GT(row.max_rel_error, 1e-4) << row.name;  // the fault's size, not a rounding-level miss
    std::printf("%-16s max_rel %.3e (caught)\n", row.name.c_str(), row.max_rel_error);
  }
  EXPECT_EQ(ActiveBackwardFault().load(), BackwardFault::kNone);  // the scope ended
}

// Without a fault the same layer functions give the unperturbed gradient.
TEST(LayerGradcheck, NoFaultIsActiveOutsideTheControls) {
  EXPECT_EQ(ActiveBackwardFault().load(), BackwardFault::kNone);
  ExpectPasses(CheckElu({}));
}

}  // namespace
}  // namespace zdepth::nn
