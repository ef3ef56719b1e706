// Verifies every analytic gradient of the trainer and writes results/gradcheck/summary.json.
//
// Loss terms: the trainer's hand-written backward passes (src/losses/) against the sum of
// the Ceres autodiff functors of cost_functions/ over every pixel, in double precision on
// random data (src/gradcheck/loss_gradient_checks.h), the total under both appearance
// losses (the paper's and ssim_l1). A negative control runs the total with one term's
// backward sign flipped, and must be reported as failing.
//
// Layers: every layer's dInput, dWeight and dBias (conv stride 1 and 2 with border padding,
// upsample, concat, ELU, sigmoid, scale) and DepthNet end to end (tiny channels, a random
// subset of its weights) against central finite differences, tolerance 1e-6
// (src/nn/layer_gradcheck.h); their negative control is ELU's backward with the "+ 1" of
// dy/dx = y + 1 dropped, which must fail too.
//
// Prints one row per check (name, entries compared, max abs err, max rel err, tolerance,
// verdict); exits 1 if any check fails or the negative control is not caught.
//
//   build/experiments/gradcheck --output=results/gradcheck/summary.json

#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "src/common/gradient_comparison.h"
#include "src/gradcheck/loss_gradient_checks.h"
#include "src/io/json_writer.h"
#include "src/nn/layer_gradcheck.h"

DEFINE_string(output, "results/gradcheck/summary.json", "JSON summary to write");
DEFINE_uint32(seed, 5, "seed of the random images, disparities and confidence maps");
DEFINE_double(tolerance, 1e-8, "maximum relative error of the loss-term checks");
DEFINE_double(floor, 1e-13, "absolute floor of the relative error's denominator (loss terms)");
DEFINE_string(negative_control, "dc",
              "term whose backward sign is flipped in the negative control: pm, vr, ds, dc or ssim "
              "(ssim: under the ssim_l1 appearance loss)");
DEFINE_uint64(layer_seed, 7, "seed of the layer and DepthNet finite-difference checks");
DEFINE_int32(depthnet_seeds, 3, "independent DepthNet nets checked (seeds layer_seed + 100 k)");
DEFINE_double(depthnet_step, 1e-5, "step h of DepthNet's four-point finite differences");

namespace zdepth {
namespace {

// A check: its JSON section ("terms" or "layers"; "rows" only lists it among the rows), its
// key there, and the function that runs it.
struct Check {
  std::string section;
  std::string key;
  std::function<GradientCheckRow()> run;
};

std::vector<Check> RegisteredChecks(const LossCheckConfig& config, const nn::LayerCheckOptions& layers) {
  return {
      {"terms", "pm", [=] { return CheckPatchMatchingGradient(config); }},
      {"terms", "vr", [=] { return CheckViewReconstructionGradient(config); }},
      {"terms", "ds", [=] { return CheckSmoothnessGradient(config); }},
      {"terms", "dc", [=] { return CheckConsistencyGradient(config); }},
      {"terms", "ssim", [=] { return CheckSsimGradient(config); }},
      {"terms", "conf", [=] { return CheckConfidenceGradient(config); }},
      {"terms", "total", [=] { return CheckTotalGradient(config); }},
      {"terms", "total_ssim_l1",
       [=] { return CheckTotalGradient(config, LossTerm::kNone, AppearanceLoss::kSsimL1); }},
      {"layers", "conv_s1", [=] { return nn::CheckConvStride1(layers); }},
      {"layers", "conv_s2", [=] { return nn::CheckConvStride2(layers); }},
      {"layers", "upsample", [=] { return nn::CheckUpsample(layers); }},
      {"layers", "concat", [=] { return nn::CheckConcat(layers); }},
      {"layers", "elu", [=] { return nn::CheckElu(layers); }},
      {"layers", "sigmoid", [=] { return nn::CheckSigmoid(layers); }},
      {"rows", "scale", [=] { return nn::CheckScale(layers); }},
      {"layers", "depthnet", [=] { return nn::CheckDepthNet(layers); }},
  };
}

struct Result {
  Check check;
  GradientCheckRow row;
};

void PrintHeader() {
  std::printf("%-34s %9s %12s %12s %10s %10s  %s\n", "check", "compared", "max abs err",
              "max rel err", "tolerance", "floor", "verdict");
}

void PrintRow(const GradientCheckRow& row, const std::string& verdict) {
  std::printf("%-34s %9zu %12.3e %12.3e %10.1e %10.1e  %s\n", row.name.c_str(), row.compared,
              row.max_abs_error, row.max_rel_error, row.tolerance, row.floor, verdict.c_str());
  std::fflush(stdout);
}

// One row of "rows". A non-finite error (CompareGradients stores a NaN difference as inf)
// is written as null.
nlohmann::ordered_json RowJson(const GradientCheckRow& row, bool expect_fail) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["name"] = row.name;
  j["compared"] = row.compared;
  j["max_abs_error"] = row.max_abs_error;
  j["max_rel_error"] = row.max_rel_error;
  j["tolerance"] = row.tolerance;
  j["floor"] = row.floor;
  j["passed"] = row.passed();
  j["expected_to_fail"] = expect_fail;
  return j;
}

// {"<key>": max relative error} of the checks in `section`.
nlohmann::ordered_json Section(const std::vector<Result>& results, const std::string& section) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const Result& r : results)
    if (r.check.section == section) out[r.check.key] = r.row.max_rel_error;
  return out;
}

bool WriteSummary(const std::string& path, const std::vector<Result>& results,
                  const GradientCheckRow& control, const std::vector<GradientCheckRow>& layer_controls,
                  bool caught) {
  nlohmann::ordered_json summary = nlohmann::ordered_json::object();
  summary["terms"] = Section(results, "terms");
  summary["layers"] = Section(results, "layers");
  summary["negative_control_caught"] = caught;
  nlohmann::ordered_json negative = nlohmann::ordered_json::object();
  negative["flipped_term"] = FLAGS_negative_control;
  negative["max_rel_error"] = control.max_rel_error;
  summary["negative_control"] = negative;
  nlohmann::ordered_json layer_section = nlohmann::ordered_json::object();
  for (const GradientCheckRow& c : layer_controls) layer_section[c.name] = c.max_rel_error;
  summary["layer_negative_controls"] = layer_section;
  summary["seed"] = FLAGS_seed;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const Result& r : results) rows.push_back(RowJson(r.row, false));
  rows.push_back(RowJson(control, true));
  for (const GradientCheckRow& c : layer_controls) rows.push_back(RowJson(c, true));
  summary["rows"] = rows;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!(out << JsonText(summary))) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

int Run() {
  LossTerm flipped;
  if (!ParseLossTerm(FLAGS_negative_control, &flipped) || flipped == LossTerm::kNone) {
    std::cerr << "gradcheck: --negative_control must be pm, vr, ds, dc or ssim, got '"
              << FLAGS_negative_control << "'\n";
    return 2;
  }
  if (!(FLAGS_tolerance > 0.0) || !(FLAGS_floor > 0.0)) {
    std::cerr << "gradcheck: --tolerance and --floor must be > 0\n";
    return 2;
  }
  LossCheckConfig config;
  config.seed = FLAGS_seed;
  config.tolerance = FLAGS_tolerance;
  config.floor = FLAGS_floor;

  nn::LayerCheckOptions layers;
  layers.seed = FLAGS_layer_seed;
  layers.depthnet_seeds = FLAGS_depthnet_seeds;
  layers.depthnet_step = FLAGS_depthnet_step;

  PrintHeader();
  std::vector<Result> results;
  bool all_passed = true;
  for (const Check& check : RegisteredChecks(config, layers)) {
    const GradientCheckRow row = check.run();
    PrintRow(row, row.passed() ? "pass" : "FAIL");
    all_passed &= row.passed();
    results.push_back({check, row});
  }
  // L_SSIM has a weight only under ssim_l1, L_PM only under the paper's appearance loss.
  const AppearanceLoss control_appearance =
      flipped == LossTerm::kSsim ? AppearanceLoss::kSsimL1 : AppearanceLoss::kZnccL1;
  const GradientCheckRow control = CheckTotalGradient(config, flipped, control_appearance);
  PrintRow(control, control.passed() ? "NOT CAUGHT" : "caught (expected to fail)");
  bool caught = !control.passed();
  const std::vector<GradientCheckRow> layer_controls = nn::RunLayerNegativeControls(layers);
  for (const GradientCheckRow& c : layer_controls) {
    PrintRow(c, c.passed() ? "NOT CAUGHT" : "caught (expected to fail)");
    caught &= !c.passed();
  }

  if (!WriteSummary(FLAGS_output, results, control, layer_controls, caught)) {
    std::cerr << "gradcheck: cannot write '" << FLAGS_output << "'\n";
    return 1;
  }
  const bool ok = all_passed && caught;
  std::printf("gradcheck: %s; wrote %s\n", ok ? "all checks passed, negative controls caught" : "FAILED",
              FLAGS_output.c_str());
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("gradient checks of the trainer against the Ceres functors");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return zdepth::Run();
}
