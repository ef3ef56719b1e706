// The gradient checks of experiments/gradcheck as tests: the trainer's analytic loss
// gradients (src/losses/) against the summed Ceres autodiff functors, max relative
// error <= 1e-8, under both appearance losses, and the negative control: a backward
// with one term's sign flipped must fail the same check.

#include <gtest/gtest.h>

#include "src/gradcheck/loss_gradient_checks.h"

namespace zdepth {
namespace {

void ExpectPasses(const GradientCheckRow& row) {
  EXPECT_TRUE(row.passed()) << row.name << ": max rel err " << row.max_rel_error << ", max abs err "
                            << row.max_abs_error << " over " << row.compared << " entries";
  EXPECT_LE(row.max_rel_error, 1e-8) << row.name;
  EXPECT_GT(row.compared, 1000u) << row.name;
}

TEST(LossGradients, PatchMatchingMatchesCeres) { ExpectPasses(CheckPatchMatchingGradient({})); }
TEST(LossGradients, ViewReconstructionMatchesCeres) { ExpectPasses(CheckViewReconstructionGradient({})); }
TEST(LossGradients, SmoothnessMatchesCeres) { ExpectPasses(CheckSmoothnessGradient({})); }
TEST(LossGradients, ConsistencyMatchesCeres) { ExpectPasses(CheckConsistencyGradient({})); }
TEST(LossGradients, SsimMatchesCeres) { ExpectPasses(CheckSsimGradient({})); }
TEST(LossGradients, ConfidenceMatchesCeres) { ExpectPasses(CheckConfidenceGradient({})); }
TEST(LossGradients, MultiScaleTotalMatchesCeres) { ExpectPasses(CheckTotalGradient({})); }
TEST(LossGradients, MultiScaleSsimL1TotalMatchesCeres) {
  ExpectPasses(CheckTotalGradient({}, LossTerm::kNone, AppearanceLoss::kSsimL1));
}

TEST(LossGradients, AnotherSeedPasses) {
  LossCheckConfig config;
  config.seed = 12345;
  ExpectPasses(CheckPatchMatchingGradient(config));
  ExpectPasses(CheckTotalGradient(config));
}

// A sign flipped in the backward of any one term is caught by the same comparison.
TEST(LossGradients, FlippedSignInAnyTermIsCaught) {
  for (LossTerm term : {LossTerm::kPatchMatching, LossTerm::kViewReconstruction, LossTerm::kSmoothness,
                        LossTerm::kConsistency}) {
    const GradientCheckRow row = CheckTotalGradient({}, term);
    EXPECT_FALSE(row.passed()) << LossTermName(term);
    EXPECT_GT(row.max_rel_error, 1e-3) << LossTermName(term);
  }
  // Under ssim_l1 every weighted term, L_SSIM included.
  for (LossTerm term : {LossTerm::kSsim, LossTerm::kViewReconstruction, LossTerm::kSmoothness,
                        LossTerm::kConsistency}) {
    const GradientCheckRow row = CheckTotalGradient({}, term, AppearanceLoss::kSsimL1);
    EXPECT_FALSE(row.passed()) << LossTermName(term);
    EXPECT_GT(row.max_rel_error, 1e-3) << LossTermName(term);
  }
}

}  // namespace
}  // namespace zdepth
