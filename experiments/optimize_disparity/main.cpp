// Per-image disparity optimisation of the paper's objective with Ceres (issue 4), and
// OpenCV's SGBM, BM and SGBM + WLS on the same pair, all scored by one evaluator.
//
//   build/experiments/optimize_disparity                      # Aloe at scale 0.5
//   build/experiments/optimize_disparity --left L.png --right R.png [--gt GT.png --gt_scale 256]
//
// flags -> validate -> load the pair -> disparity range -> Ceres optimisation (build the
// per-level problems, solve) -> baselines -> evaluate -> write results.

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "experiments/optimize_disparity/baselines.h"
#include "experiments/optimize_disparity/report.h"
#include "src/eval/disparity_metrics.h"
#include "src/io/integer_list.h"
#include "src/io/stereo_pair.h"
#include "src/optimize/coarse_to_fine.h"
#include "src/optimize/disparity_range.h"

DEFINE_string(left, "data/middlebury/aloe/aloeL.jpg", "Left view of a rectified pair.");
DEFINE_string(right, "data/middlebury/aloe/aloeR.jpg", "Right view.");
DEFINE_string(gt, "data/middlebury/aloe/aloeGT.png",
              "Ground-truth left disparity (8/16-bit, 0 = unknown); empty for none. Used by "
              "default only with the default --left/--right.");
DEFINE_double(gt_scale, 1.0, "Stored GT value per pixel of disparity (Middlebury 1, KITTI 256).");
DEFINE_double(scale, 0.5, "Image scale in (0, 1]; every method and the GT at this size.");
DEFINE_string(out, "results/optimize_disparity", "Output folder (created).");
DEFINE_double(max_disparity, 0.0,
              "Disparity search range [0, max] in px at the evaluated size; 0 = estimate it "
              "from the pair (src/optimize/disparity_range.h).");
DEFINE_double(w_p, 0.5, "w_p of Eq. 2, patch matching (ZNCC) loss; the paper's value.");
DEFINE_double(w_v, 1.0, "w_v, view reconstruction (L1) loss; the paper's value.");
DEFINE_double(w_d, 0.1, "w_d, edge-aware disparity smoothness; the paper's value.");
DEFINE_double(w_c, 1.0, "w_c, left-right disparity consistency; the paper's value.");
DEFINE_string(patch_sizes, "5,5,7,9",
              "ZNCC patch size per pyramid level, finest first; their count is the number of "
              "levels. The paper's 5, 5, 7, 9 on scales 1, 1/2, 1/4, 1/8.");
DEFINE_string(disparity_unit, "width",
              "Unit of disparity in L_DS and L_DC: 'width' (fraction of the level's width, the "
              "definition of src/losses/paper_loss.h) or 'pixel' (an ablation only).");
DEFINE_string(surrogate, "charbonnier",
              "What the solvers minimise: 'charbonnier' (the L1 terms smoothed, deltas below) or "
              "'paper' (|e| as Eq. 2 writes it; L-BFGS only).");
DEFINE_string(solver, "lbfgs", "'lbfgs' (ceres::GradientProblem) or 'lm' (Levenberg-Marquardt).");
DEFINE_string(linear_solver, "sparse_normal_cholesky",
              "LM's linear solver: sparse_normal_cholesky or cgnr.");
DEFINE_int32(max_iterations, 25, "Solver iterations per round and level.");
DEFINE_int32(max_rounds, 2, "Solves per level, separated by re-picking the L_DC taps.");
DEFINE_double(function_tolerance, 1e-6, "Ceres' relative function tolerance.");
DEFINE_int32(search_radius, 2, "Discrete search: integer offsets +-radius px around the upsampled estimate.");
DEFINE_int32(search_spread, 2, "Discrete search: also the upsampled values this many px away.");
DEFINE_int32(propagation_sweeps, 1, "Discrete search: propagation sweeps per level (0 = none).");
DEFINE_double(charbonnier_intensity, 0.01, "Charbonnier delta of L_VR (intensity in [0, 1]).");
DEFINE_double(charbonnier_disparity, 0.1, "Charbonnier delta of L_DS and L_DC (px).");
DEFINE_bool(refine, true, "Run the Ceres refinement (false: discrete stages only, for ablations).");
DEFINE_int32(finest_refined_level, 0,
             "Ceres refines levels >= this one only (level 0 is the finest); for comparing "
             "solvers on the coarse levels.");
DEFINE_bool(fill_occlusions, true,
            "Added ingredient: left-right check and background fill of the inconsistent "
            "pixels after the finest level (src/optimize/occlusion_fill.h).");
DEFINE_double(fill_tolerance, 1.0, "Left-right check tolerance in px.");
DEFINE_bool(fill_every_level, false, "Fill after every level, not only the finest.");
DEFINE_bool(baselines, true, "Also run OpenCV's SGBM, SGBM + WLS and BM.");
DEFINE_bool(pictures, true, "Write the PNGs (false: numbers and reports only, for ablations).");
DEFINE_int32(threads, 2, "Threads for the search and the Ceres evaluations.");

namespace zdepth {
namespace {

void Progress(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

DisparityOptimizerOptions OptionsFromFlags() {
  DisparityOptimizerOptions o;
  o.weights = {FLAGS_w_p, FLAGS_w_v, FLAGS_w_d, FLAGS_w_c};
  o.patch_sizes = ParseIntegerList(FLAGS_patch_sizes, "--patch_sizes");
  if (FLAGS_disparity_unit == "width") o.unit = DisparityUnit::kWidth;
  else if (FLAGS_disparity_unit == "pixel") o.unit = DisparityUnit::kPixel;
  else throw InputError("--disparity_unit must be 'width' or 'pixel', not '" + FLAGS_disparity_unit + "'");
  if (FLAGS_solver == "lbfgs") o.solve.solver = SolverKind::kLbfgs;
  else if (FLAGS_solver == "lm") o.solve.solver = SolverKind::kLevenbergMarquardt;
  else throw InputError("--solver must be 'lbfgs' or 'lm', not '" + FLAGS_solver + "'");
  if (FLAGS_linear_solver == "sparse_normal_cholesky") o.solve.linear_solver = ceres::SPARSE_NORMAL_CHOLESKY;
  else if (FLAGS_linear_solver == "cgnr") o.solve.linear_solver = ceres::CGNR;
  else throw InputError("--linear_solver must be 'sparse_normal_cholesky' or 'cgnr'");
  o.solve.max_iterations = FLAGS_max_iterations;
  o.solve.max_rounds = FLAGS_max_rounds;
  o.solve.function_tolerance = FLAGS_function_tolerance;
  o.solve.num_threads = FLAGS_threads;
  o.search = {FLAGS_search_radius, FLAGS_search_spread, FLAGS_propagation_sweeps};
  if (FLAGS_surrogate != "charbonnier" && FLAGS_surrogate != "paper") {
    throw InputError("--surrogate must be 'charbonnier' or 'paper', not '" + FLAGS_surrogate + "'");
  }
  o.surrogate = {FLAGS_surrogate == "charbonnier", FLAGS_charbonnier_intensity, FLAGS_charbonnier_disparity};
  o.refine = FLAGS_refine;
  o.finest_refined_level = FLAGS_finest_refined_level;
  o.fill_occlusions = FLAGS_fill_occlusions;
  o.fill_tolerance = FLAGS_fill_tolerance;
  o.fill_every_level = FLAGS_fill_every_level;
  if (!(FLAGS_max_disparity >= 0.0)) throw InputError("--max_disparity must be >= 0 (0 = estimate)");
  if (!(FLAGS_function_tolerance > 0.0)) throw InputError("--function_tolerance must be > 0");
  if (FLAGS_threads < 1) throw InputError("--threads must be >= 1");
  o.max_disparity = 1.0;  // placeholder for validation; the real range is set after loading
  try {
    ValidateOptimizerOptions(o);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  return o;
}

StereoPair LoadInput() {
  StereoPairOptions o;
  o.left_path = FLAGS_left;
  o.right_path = FLAGS_right;
  const bool default_pair = gflags::GetCommandLineFlagInfoOrDie("left").is_default &&
                            gflags::GetCommandLineFlagInfoOrDie("right").is_default;
  const bool gt_given = !gflags::GetCommandLineFlagInfoOrDie("gt").is_default;
  if (gt_given || default_pair) o.gt_path = FLAGS_gt;
  o.gt_scale = FLAGS_gt_scale;
  o.scale = FLAGS_scale;
  return LoadStereoPair(o);
}

std::string CommandLine(int argc, char** argv) {
  std::string s = "build/experiments/optimize_disparity";
  for (int i = 1; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

std::string DescribeOptimizer(const DisparityOptimizerOptions& o) {
  std::ostringstream s;
  s << "w_p " << o.weights.pm << ", w_v " << o.weights.vr << ", w_d " << o.weights.ds
    << ", w_c " << o.weights.dc << "; patch sizes";
  for (int n : o.patch_sizes) s << " " << n;
  s << " (level 0 first); L_DS/L_DC unit " << FLAGS_disparity_unit << "; solver " << SolverName(o.solve.solver);
  if (o.solve.solver == SolverKind::kLevenbergMarquardt) s << " (" << FLAGS_linear_solver << ")";
  s << ", " << o.solve.max_iterations << " iterations x " << o.solve.max_rounds
    << " rounds per level, function tolerance " << o.solve.function_tolerance << "; Charbonnier delta "
    << o.surrogate.intensity_delta << " (intensity), " << o.surrogate.disparity_delta
    << " px; search radius " << o.search.radius << ", spread " << o.search.spread << ", "
    << o.search.sweeps << " propagation sweep(s); refine " << (o.refine ? "on" : "off")
    << " (levels >= " << o.finest_refined_level << ")"
    << "; occlusion fill " << (o.fill_occlusions ? "on" : "off") << " (tolerance " << o.fill_tolerance
    << " px" << (o.fill_every_level ? ", every level" : ", finest level") << "); "
    << FLAGS_threads << " threads";
  return s.str();
}

template <typename F>
MethodResult Timed(const std::string& key, const std::string& label, F&& run) {
  MethodResult m;
  m.key = key;
  m.label = label;
  const auto start = std::chrono::steady_clock::now();
  m.disparity = run();
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Progress(label + ": " + std::to_string(m.seconds) + " s");
  return m;
}

void Evaluate(const StereoPair& pair, int computed_from_column, MethodResult* m) {
  m->evaluation = EvaluateAgainstGt(m->disparity, pair.gt);
  Image columns(pair.gt.width, pair.gt.height, 1, 0.0f);
  for (int y = 0; y < columns.height; ++y)
    for (int x = computed_from_column; x < columns.width; ++x) columns.at(0, y, x) = 1.0f;
  m->computed_columns = EvaluateDisparity(m->disparity, pair.gt, &columns);
  const DisparityMetrics& a = m->evaluation->all;
  char line[200];
  std::snprintf(line, sizeof(line), "  %-10s all: bad2 %.2f %%  avgerr %.2f px  density %.3f | nonocc: bad2 %.2f %%",
                m->key.c_str(), a.bad2, a.avgerr, a.density, m->evaluation->nonocc.bad2);
  Progress(line);
}

int Run(const std::string& command) {
  DisparityOptimizerOptions options = OptionsFromFlags();
  omp_set_num_threads(FLAGS_threads);
  const StereoPair pair = LoadInput();
  Progress("pair '" + pair.name + "': " + std::to_string(pair.left.width) + "x" +
           std::to_string(pair.left.height) + (pair.has_gt() ? ", with GT" : ", no GT"));
  std::filesystem::create_directories(FLAGS_out);

  RunDescription run;
  run.image = pair.name;
  run.scale = pair.scale;
  run.width = pair.left.width;
  run.height = pair.left.height;
  run.command = command;

  std::vector<MethodResult> methods;
  DisparityOptimizerResult ours;
  methods.push_back(Timed("ceres", "ours (Ceres, Eq. 2)", [&] {
    if (FLAGS_max_disparity > 0.0) {
      options.max_disparity = FLAGS_max_disparity;
      run.max_disparity_source = "--max_disparity";
    } else {
      const DisparityRangeEstimate e = EstimateMaxDisparity(pair.left, pair.right, options);
      options.max_disparity = e.max_disparity;
      char text[160];
      std::snprintf(text, sizeof(text), "estimated from the pair: %.1f %% of the coarsest left pixels "
                    "are reliable (left-right check, 3x3 median)", 100.0 * e.reliable_fraction);
      run.max_disparity_source = text;
    }
    run.max_disparity = options.max_disparity;
    Progress("disparity range [0, " + std::to_string(options.max_disparity) + "] px (" +
             run.max_disparity_source + ")");
    ours = OptimizeDisparity(pair.left, pair.right, options, Progress);
    return FieldToImage(ours.fields.left, ours.fields.width, ours.fields.height);
  }));
  run.optimizer_settings = DescribeOptimizer(options);

  const MatcherSettings settings = SettingsFor(pair.left.width, static_cast<int>(std::ceil(options.max_disparity)));
  run.baseline_settings = DescribeSettings(settings);
  run.computed_from_column = settings.num_disparities;
  if (FLAGS_baselines) {
    methods.push_back(Timed("sgbm", "OpenCV SGBM (3-way)", [&] { return RunSgbm(pair.left, pair.right, settings); }));
    methods.push_back(Timed("sgbm_wls", "OpenCV SGBM + WLS", [&] { return RunSgbmWls(pair.left, pair.right, settings); }));
    methods.push_back(Timed("bm", "OpenCV BM", [&] { return RunBm(pair.left, pair.right, settings); }));
  }

  Image visible;
  if (pair.has_gt()) {
    visible = NonOccludedMask(pair.gt);
    for (MethodResult& m : methods) Evaluate(pair, settings.num_disparities, &m);
  }
  for (const MethodResult& m : methods) {
    if (!FLAGS_pictures) break;
    WriteMethodPictures(FLAGS_out, m, pair.has_gt() ? &pair.gt : nullptr, pair.has_gt() ? &visible : nullptr,
                        options.max_disparity);
  }
  if (pair.has_gt() && FLAGS_pictures) {
    MethodResult gt{"gt", "ground truth", pair.gt, 0.0, std::nullopt, std::nullopt};
    WriteMethodPictures(FLAGS_out, gt, nullptr, nullptr, options.max_disparity);
  }
  WriteCeresReports(FLAGS_out, ours);
  WriteCsv(FLAGS_out, methods, ours);
  WriteSummaryJson(FLAGS_out + "/summary.json", run, methods);
  WriteSummaryMarkdown(FLAGS_out + "/summary.md", run, methods, ours);
  Progress("wrote " + FLAGS_out + "/summary.json, summary.md and the pictures");
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("Per-image disparity optimisation of the paper's objective with Ceres, "
                          "against OpenCV's SGBM, SGBM + WLS and BM.");
  const std::string command = zdepth::CommandLine(argc, argv);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    return zdepth::Run(command);
  } catch (const zdepth::InputError& e) {
    std::fprintf(stderr, "optimize_disparity: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "optimize_disparity: error: %s\n", e.what());
  }
  return 1;
}
