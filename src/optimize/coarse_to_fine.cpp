#include "src/optimize/coarse_to_fine.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "src/image/patch_statistics.h"
#include "src/image/pyramid.h"
#include "src/optimize/stereo_levels.h"

namespace zdepth {
namespace {

double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string Describe(const LevelReport& r) {
  char line[256];
  std::snprintf(line, sizeof(line), "level %d (%dx%d, patch %d, max_d %.1f): search %.2f s, L_total %.5f",
                r.level, r.width, r.height, r.patch_size, r.max_disparity, r.search_seconds,
                r.after_search.total);
  std::string s = line;
  if (r.refined) {
    std::snprintf(line, sizeof(line), " -> %.5f after %s (%d iterations, %zu rounds, %.2f s)",
                  r.solve.after.total, "Ceres", r.solve.iterations, r.solve.full_reports.size(),
                  r.solve.seconds);
    s += line;
  }
  if (r.fill.filled_left + r.fill.filled_right > 0) {
    std::snprintf(line, sizeof(line), "; filled %zu + %zu inconsistent pixels", r.fill.filled_left,
                  r.fill.filled_right);
    s += line;
  }
  return s;
}

}  // namespace

void ValidateOptimizerOptions(const DisparityOptimizerOptions& o) {
  if (o.patch_sizes.empty()) throw std::invalid_argument("need at least one pyramid level (patch size)");
  for (int n : o.patch_sizes) {
    if (n < 1 || n % 2 == 0 || n > kMaxPatchSize) {
      throw std::invalid_argument("patch size " + std::to_string(n) + " must be odd and in [1, " +
                                  std::to_string(kMaxPatchSize) + "]");
    }
  }
  const LossWeights& w = o.weights;
  for (double v : {w.pm, w.vr, w.ds, w.dc}) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument("energy weights must be finite and >= 0");
  }
  if (!(w.pm > 0.0 || w.vr > 0.0)) {
    throw std::invalid_argument("at least one data term (w_p or w_v) must be > 0");
  }
  if (!(o.max_disparity > 0.0) || !std::isfinite(o.max_disparity)) {
    throw std::invalid_argument("max_disparity must be > 0");
  }
  if (o.search.radius < 0 || o.search.spread < 1 || o.search.sweeps < 0) {
    throw std::invalid_argument("search radius >= 0, spread >= 1, sweeps >= 0 required");
  }
  if (o.solve.max_iterations < 0 || o.solve.max_rounds < 1 || o.solve.num_threads < 1) {
    throw std::invalid_argument("iterations >= 0, rounds >= 1, threads >= 1 required");
  }
  if (!(o.fill_tolerance >= 0.0)) throw std::invalid_argument("fill tolerance must be >= 0");
  if (o.surrogate.charbonnier && (!(o.surrogate.intensity_delta > 0.0) || !(o.surrogate.disparity_delta > 0.0))) {
    throw std::invalid_argument("Charbonnier deltas must be > 0");
  }
  if (!o.surrogate.charbonnier && o.refine && o.solve.solver != SolverKind::kLbfgs) {
    throw std::invalid_argument("the paper's form (no Charbonnier) needs the L-BFGS solver: |e| is no least-squares residual");
  }
}

DisparityOptimizerResult OptimizeDisparity(const Image& left, const Image& right,
                                           const DisparityOptimizerOptions& options,
                                           const std::function<void(const std::string&)>& progress) {
  ValidateOptimizerOptions(options);
  const auto start = std::chrono::steady_clock::now();
  const int num_levels = static_cast<int>(options.patch_sizes.size());
  const std::vector<StereoLevel> levels = BuildStereoLevels(left, right, num_levels);
  DisparityOptimizerResult result;
  DisparityFields& fields = result.fields;
  for (int k = num_levels - 1; k >= 0; --k) {
    const StereoLevel& level = levels[k];
    LevelReport report;
    report.level = k;
    report.width = level.width();
    report.height = level.height();
    report.patch_size = options.patch_sizes[k];
    report.max_disparity = options.max_disparity * DisparityScale(left.width, level.width());

    const auto search_start = std::chrono::steady_clock::now();
    if (k == num_levels - 1) {
      WinnerTakeAll(level, report.patch_size, options.weights, report.max_disparity, &fields);
    } else {
      fields = UpsampleFields(fields, level.width(), level.height());
      LocalSearch(level, report.patch_size, options.weights, report.max_disparity, options.search, &fields);
    }
    report.search_seconds = Since(search_start);
    const bool fill = options.fill_occlusions && (k == 0 || options.fill_every_level);
    ConsistencyMasks before_refinement;
    if (fill) before_refinement = CheckConsistency(fields, options.fill_tolerance);

    PaperEnergy energy(level, report.patch_size, options.weights, options.surrogate, options.unit, fields);
    report.after_search = energy.Objective(FlattenFields(fields).data());
    if (options.refine && options.solve.max_iterations > 0 && k >= options.finest_refined_level) {
      LevelSolveOptions solve = options.solve;
      solve.max_disparity = report.max_disparity;
      report.solve = SolveLevel(&energy, solve, &fields);
      report.refined = true;
    }
    if (fill) {
      const ConsistencyMasks after = CheckConsistency(fields, options.fill_tolerance);
      report.fill = FillInconsistentPixels(Intersect(before_refinement, after), &fields);
    }
    if (progress) progress(Describe(report));
    result.levels.push_back(std::move(report));
  }
  result.seconds = Since(start);
  return result;
}

DisparityOptimizerResult RefineDisparity(const Image& left, const Image& right,
                                         const DisparityOptimizerOptions& options,
                                         const DisparityFields& initial) {
  ValidateOptimizerOptions(options);
  if (initial.width < 1 || initial.height < 1 ||
      initial.left.size() != static_cast<std::size_t>(initial.width) * initial.height ||
      initial.right.size() != initial.left.size()) {
    throw std::invalid_argument("the initial disparity fields are empty or inconsistent");
  }
  const auto start = std::chrono::steady_clock::now();
  const StereoLevel level = BuildStereoLevels(left, right, 1)[0];
  DisparityOptimizerResult result;
  result.fields = initial.width == level.width() && initial.height == level.height()
                      ? initial
                      : UpsampleFields(initial, level.width(), level.height());
  LevelReport report;
  report.width = level.width();
  report.height = level.height();
  report.patch_size = options.patch_sizes[0];
  report.max_disparity = options.max_disparity * DisparityScale(left.width, level.width());
  PaperEnergy energy(level, report.patch_size, options.weights, options.surrogate, options.unit, result.fields);
  report.after_search = energy.Objective(FlattenFields(result.fields).data());
  if (options.solve.max_iterations > 0) {
    LevelSolveOptions solve = options.solve;
    solve.max_disparity = report.max_disparity;
    report.solve = SolveLevel(&energy, solve, &result.fields);
    report.refined = true;
  }
  result.levels.push_back(std::move(report));
  result.seconds = Since(start);
  return result;
}

}  // namespace zdepth
