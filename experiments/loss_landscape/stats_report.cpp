#include "experiments/loss_landscape/stats_report.h"

#include <cmath>
#include <cstdarg>
#include <functional>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "src/io/json_writer.h"
#include "src/io/stereo_pair.h"

namespace zdepth {
namespace {

const char* const kClassNames[] = {"low", "mid", "high"};

std::string Format(const char* format, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

std::ofstream OpenForWriting(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write '" + path + "'");
  return out;
}

void Close(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out) throw InputError("error while writing '" + path + "'");
}

// The pixel subsets the figures are given for.
struct Subsets {
  std::function<bool(const PixelRecord&)> all = [](const PixelRecord&) { return true; };
  static std::function<bool(const PixelRecord&)> Texture(int c) {
    return [c](const PixelRecord& r) { return r.texture_class == c; };
  }
  static std::function<bool(const PixelRecord&)> Edge(double range, bool edge) {
    return [range, edge](const PixelRecord& r) { return IsDepthEdge(r, range) == edge; };
  }
};

// The four figures of stats.json for one subset (null where the subset is empty and a
// figure is not a number).
nlohmann::ordered_json FiguresJson(const ShapeSummary& s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["argmin_within_1px"] = s.argmin_within_1px;
  j["argmin_within_2px"] = s.argmin_within_2px;
  j["mean_local_minima"] = s.mean_local_minima;
  j["basin_width_px"] = s.basin_width_px;
  return j;
}

// Summaries of every loss over one subset.
std::vector<ShapeSummary> PerLoss(const std::vector<PixelRecord>& records,
                                  const std::function<bool(const PixelRecord&)>& keep) {
  std::vector<ShapeSummary> s;
  for (int l = 0; l < kNumLosses; ++l) s.push_back(Summarise(records, l, keep));
  return s;
}

// A figure with its standard error.
struct Estimate {
  double value = 0.0;
  double se = 0.0;
};
Estimate Within1(const ShapeSummary& s) { return {s.argmin_within_1px, s.se_within_1px}; }
Estimate Minima(const ShapeSummary& s) { return {s.mean_local_minima, s.se_local_minima}; }
Estimate Basin(const ShapeSummary& s) { return {s.basin_width_px, s.se_basin_width}; }
Estimate Minus(const Estimate& a, const Estimate& b) { return {a.value - b.value, std::hypot(a.se, b.se)}; }

// +1 if a exceeds b by more than 2 standard errors of the difference, -1 if b exceeds a
// by as much, 0 otherwise.
int Compare(const Estimate& a, const Estimate& b) {
  const Estimate d = Minus(a, b);
  return d.value > 2 * d.se ? 1 : d.value < -2 * d.se ? -1 : 0;
}

std::string Relation(const Estimate& a, const Estimate& b) {
  const int c = Compare(a, b);
  return c > 0 ? "larger than" : c < 0 ? "smaller than" : "within noise of";
}

// Comparisons "a > b" that the claim predicts, and how they came out.
class Tally {
 public:
  void Add(const Estimate& predicted_larger, const Estimate& predicted_smaller) {
    const int c = Compare(predicted_larger, predicted_smaller);
    ++total_;
    favourable_ += c > 0;
    contrary_ += c < 0;
  }
  // Supported: all comparisons favour the claim; Contradicted: all go against it; Not
  // supported: none favours it; Partly supported: the rest.
  std::string Verdict() const {
    if (favourable_ == total_) return "**Supported**";
    if (contrary_ == total_) return "**Contradicted**";
    if (favourable_ == 0) return "**Not supported**";
    return "**Partly supported**";
  }
  std::string Favourable() const { return std::to_string(favourable_); }

 private:
  int total_ = 0;
  int favourable_ = 0;
  int contrary_ = 0;
};

const std::string& Name(int loss) { return LossNames()[loss]; }

}  // namespace

void WriteStatsJson(const std::string& path, const StatsRun& run, const std::vector<PixelRecord>& records) {
  nlohmann::ordered_json stats = nlohmann::ordered_json::object();
  stats["image"] = run.image;
  stats["scale"] = run.scale;
  stats["pixels"] = run.pixels;
  stats["seed"] = run.seed;
  nlohmann::ordered_json losses = nlohmann::ordered_json::object();
  for (int l = 0; l < kNumLosses; ++l) {
    nlohmann::ordered_json loss = FiguresJson(Summarise(records, l, Subsets().all));
    nlohmann::ordered_json by_texture = nlohmann::ordered_json::object();
    for (int c = 0; c < 3; ++c) by_texture[kClassNames[c]] = FiguresJson(Summarise(records, l, Subsets::Texture(c)));
    loss["by_texture"] = by_texture;
    losses[Name(l)] = loss;
  }
  stats["losses"] = losses;
  WriteJsonFile(path, stats);
}

void WritePixelsCsv(const std::string& path, const std::vector<PixelRecord>& records,
                    const std::vector<std::string>& pair_names) {
  const bool pooled = !pair_names.empty();
  std::ofstream out = OpenForWriting(path);
  out << "x,y,gt,texture,texture_class,gt_range";
  for (int l = 0; l < kNumLosses; ++l) {
    out << "," << Name(l) << "_argmin," << Name(l) << "_minima," << Name(l) << "_basin";
  }
  out << (pooled ? ",pair\n" : "\n");
  for (const PixelRecord& r : records) {
    out << Format("%d,%d,%.2f,%.5f,%s,%.2f", r.site.x, r.site.y, r.site.gt, r.texture,
                  kClassNames[r.texture_class], r.gt_range);
    for (const CurveShape& s : r.shape) out << Format(",%.2f,%d,%.2f", s.argmin_d, s.local_minima, s.basin_width);
    if (pooled) out << "," << pair_names.at(r.pair);
    out << "\n";
  }
  Close(out, path);
}

void WriteSummary(const std::string& path, const StatsRun& run, const std::vector<PixelRecord>& records,
                  const std::vector<Representative>& representatives, const std::vector<std::string>& curves) {
  const std::vector<ShapeSummary> all = PerLoss(records, Subsets().all);
  std::vector<ShapeSummary> tex[3];
  for (int c = 0; c < 3; ++c) tex[c] = PerLoss(records, Subsets::Texture(c));
  const std::vector<ShapeSummary> edge = PerLoss(records, Subsets::Edge(run.edge_range, true));
  const std::vector<ShapeSummary> flat = PerLoss(records, Subsets::Edge(run.edge_range, false));

  std::ofstream out = OpenForWriting(path);
  out << "# Loss landscape: L1 vs ZNCC on " << run.image << "\n\n";
  out << Format("Made by `%s` (%d pixels, seed %u, scale %g; sweep d = %.2f..%.2f px step %.2f, %d samples; "
                "border %d px; %.1f s on %d threads).\n\n",
                run.command.c_str(), run.pixels, run.seed, run.scale, run.sweep.d_min, run.sweep.d_last(),
                run.sweep.step, run.sweep.count, run.border, run.seconds, run.threads);
  const bool pooled = !run.pair_names.empty();
  if (pooled) {
    out << Format("Pooled over %zu stereo pairs: the ids at positions floor(i M / n), i = 0..%zu, of the M = %zu "
                  "ids of `%s` in name order; in each pair %d pixels drawn with seed %u, as a single-pair run "
                  "would; one sweep for all pairs; texture tertiles within each pair. Pairs:",
                  run.pair_names.size(), run.pair_names.size() - 1, run.pairs_available, run.pair_source.c_str(),
                  run.pixels_per_pair, run.seed);
    for (size_t i = 0; i < run.pair_names.size(); ++i) out << (i ? ", " : " ") << run.pair_names[i];
    out << ".\n\n";
  }
  out << "Figures per loss (definitions: docs/landscape.md, section \"Definitions\"): `<=1px`, `<=2px` = fraction of "
         "pixels whose global minimum over the sweep lies within 1 (2) px of the GT disparity; `minima` = mean "
         "number of strict local minima per curve (plateaus once, sweep ends excluded); `basin` = mean width in "
         "px of the basin holding the GT disparity (0 when none does). The local-minimum count depends on the "
         "sweep step (here " << Format("%.2f", run.sweep.step) << " px): a finer step resolves sub-pixel minima.\n\n";

  out << "## All pixels\n\n| loss | <=1px | <=2px | minima | basin px | prominent minima | minima at integer d |\n"
         "|---|---:|---:|---:|---:|---:|---:|\n";
  for (int l = 0; l < kNumLosses; ++l) {
    out << Format("| %s | %.3f | %.3f | %.2f | %.2f | %.2f | %.0f %% |\n", Name(l).c_str(), all[l].argmin_within_1px,
                  all[l].argmin_within_2px, all[l].mean_local_minima, all[l].basin_width_px,
                  all[l].mean_prominent_minima, 100 * all[l].integer_minima_share);
  }
  out << Format("\nThe last two columns are diagnostics, not in stats.json: `prominent minima` = mean number of "
                "strict local minima whose prominence (the lower bounding ridge minus the minimum) is at least "
                "%.0f %% of the curve's range (max - min over the sweep); `minima at integer d` = share of all "
                "strict minima lying exactly on an integer disparity, where linear interpolation between pixel "
                "columns puts a kink in every loss.\n",
                100 * kProminentFraction);
  out << Format("\n## By texture (rank tertiles of the mean |grad I| in a %dx%d window%s; %d / %d / %d pixels)\n\n",
                run.neighbourhood.texture_window, run.neighbourhood.texture_window, pooled ? ", within each pair" : "",
                tex[0][0].pixels, tex[1][0].pixels, tex[2][0].pixels);
  out << "| loss | <=1px low / mid / high | minima low / mid / high | basin px low / mid / high |\n"
         "|---|---:|---:|---:|\n";
  for (int l = 0; l < kNumLosses; ++l) {
    out << Format("| %s | %.3f / %.3f / %.3f | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f |\n", Name(l).c_str(),
                  tex[0][l].argmin_within_1px, tex[1][l].argmin_within_1px, tex[2][l].argmin_within_1px,
                  tex[0][l].mean_local_minima, tex[1][l].mean_local_minima, tex[2][l].mean_local_minima,
                  tex[0][l].basin_width_px, tex[1][l].basin_width_px, tex[2][l].basin_width_px);
  }
  out << Format("\n## Depth edges (GT disparity range >= %.1f px in the %dx%d window: %d pixels; others: %d)\n\n",
                run.edge_range, run.neighbourhood.edge_window, run.neighbourhood.edge_window, edge[0].pixels,
                flat[0].pixels);
  out << "| loss | <=1px edge / other | minima edge / other | basin px edge / other |\n|---|---:|---:|---:|\n";
  for (int l = 0; l < kNumLosses; ++l) {
    out << Format("| %s | %.3f / %.3f | %.2f / %.2f | %.2f / %.2f |\n", Name(l).c_str(), edge[l].argmin_within_1px,
                  flat[l].argmin_within_1px, edge[l].mean_local_minima, flat[l].mean_local_minima,
                  edge[l].basin_width_px, flat[l].basin_width_px);
  }

  if (!representatives.empty()) out << "\n## Representative curves (chosen by rule, see docs/landscape.md)\n\n";
  for (size_t i = 0; i < representatives.size(); ++i) {
    const PixelRecord& r = records[representatives[i].record];
    out << Format("- %s: pixel (%d, %d), GT %.2f px, texture %.4f, GT range %.1f px: [%s](%s)\n",
                  representatives[i].role.c_str(), r.site.x, r.site.y, r.site.gt, r.texture, r.gt_range,
                  curves[i].c_str(), curves[i].c_str());
  }

  // Each verdict counts comparisons between the numbers above that favour the claim by
  // more than 2 standard errors of the difference; zncc_ms is the paper's loss.
  const int ms = kZnccMultiScale;
  out << "\n## The paper's claims against these numbers\n\n"
         "A comparison counts for or against a claim only if the difference exceeds 2 standard errors of the "
         "difference (pixels treated as independent); smaller differences count as no difference.\n\n";
  Tally minima;
  for (int l = kZncc5; l <= kZnccMultiScale; ++l) minima.Add(Minima(all[kL1]), Minima(all[l]));
  out << Format("1. *\"The patch-based ZNCC loss is more smooth\", the L1 loss \"will lead to many local minimums\"* "
                "(Fig. l1_zncc): %s: %s of the 5 ZNCC variants have fewer strict local minima per curve than L1 "
                "(l1 %.2f; zncc5 %.2f, zncc7 %.2f, zncc9 %.2f, zncc11 %.2f, zncc_ms %.2f; diagnostic, prominent "
                "minima only: l1 %.2f, zncc_ms %.2f).\n",
                minima.Verdict().c_str(), minima.Favourable().c_str(), all[kL1].mean_local_minima,
                all[kZncc5].mean_local_minima, all[kZncc7].mean_local_minima, all[kZncc9].mean_local_minima,
                all[kZncc11].mean_local_minima, all[ms].mean_local_minima, all[kL1].mean_prominent_minima,
                all[ms].mean_prominent_minima);
  Tally converge;
  converge.Add(Within1(all[ms]), Within1(all[kL1]));
  converge.Add(Basin(all[ms]), Basin(all[kL1]));
  out << Format("2. *ZNCC is \"likely to converge to the global minimum\"*: %s: zncc_ms puts its global minimum "
                "within 1 px of GT for %.1f %% of pixels vs %.1f %% for L1, and the basin holding GT is %.2f px "
                "wide vs %.2f px.\n",
                converge.Verdict().c_str(), 100 * all[ms].argmin_within_1px, 100 * all[kL1].argmin_within_1px,
                all[ms].basin_width_px, all[kL1].basin_width_px);
  const Estimate gain_low = Minus(Within1(tex[0][ms]), Within1(tex[0][kL1]));
  const Estimate gain_high = Minus(Within1(tex[2][ms]), Within1(tex[2][kL1]));
  Tally textureless;
  textureless.Add(Within1(tex[0][ms]), Within1(tex[0][kL1]));
  textureless.Add(gain_low, gain_high);
  out << Format("3. *More accurate \"in texture-less areas\", where L1 gives \"ambiguous gradients\"*: %s: in the "
                "low-texture tertile zncc_ms is within 1 px for %.1f %% vs %.1f %% for L1; its gain there "
                "(%+.1f points) is %s the gain in the high-texture tertile (%+.1f points).\n",
                textureless.Verdict().c_str(), 100 * tex[0][ms].argmin_within_1px,
                100 * tex[0][kL1].argmin_within_1px, 100 * gain_low.value,
                Relation(gain_low, gain_high).c_str(), 100 * gain_high.value);
  Tally thin;
  thin.Add(Within1(edge[ms]), Within1(edge[kL1]));
  out << Format("4. *More accurate \"in complex regions with thin structures\"*: %s: at depth-edge pixels zncc_ms "
                "is within 1 px for %.1f %% vs %.1f %% for L1 (%d pixels).\n",
                thin.Verdict().c_str(), 100 * edge[ms].argmin_within_1px, 100 * edge[kL1].argmin_within_1px,
                edge[0].pixels);
  const Estimate drop_l1 = Minus(Within1(edge[kL1]), Within1(flat[kL1]));
  const Estimate drop_ms = Minus(Within1(edge[ms]), Within1(flat[ms]));
  Tally l1_edges;
  l1_edges.Add(Within1(edge[kL1]), Within1(edge[ms]));
  l1_edges.Add(drop_l1, drop_ms);
  out << Format("5. *The L1 view-reconstruction loss \"is more sensitive to small structures and depth "
                "discontinuities\"*: %s: at depth edges L1 is within 1 px for %.1f %% vs %.1f %% for zncc_ms; "
                "from other pixels to depth edges L1 changes by %+.1f points, zncc_ms by %+.1f.\n",
                l1_edges.Verdict().c_str(), 100 * edge[kL1].argmin_within_1px, 100 * edge[ms].argmin_within_1px,
                100 * drop_l1.value, 100 * drop_ms.value);
  Tally small;
  small.Add(Within1(all[kZncc11]), Within1(all[kZncc5]));
  out << Format("6. *\"When small patch size is used ... the similarity comparison robustness will be "
                "decreased\"*: %s: within 1 px zncc5 %.1f %%, zncc7 %.1f %%, zncc9 %.1f %%, zncc11 %.1f %% "
                "(zncc11 is %s zncc5).\n",
                small.Verdict().c_str(), 100 * all[kZncc5].argmin_within_1px, 100 * all[kZncc7].argmin_within_1px,
                100 * all[kZncc9].argmin_within_1px, 100 * all[kZncc11].argmin_within_1px,
                Relation(Within1(all[kZncc11]), Within1(all[kZncc5])).c_str());
  Tally large;
  large.Add(Within1(edge[kZncc5]), Within1(edge[kZncc11]));
  out << Format("7. *A large patch \"cannot recover accurate depth at ... depth discontinuous\"*: %s: at depth "
                "edges zncc11 is within 1 px for %.1f %% vs %.1f %% for zncc5 (other pixels: %.1f %% vs "
                "%.1f %%).\n",
                large.Verdict().c_str(), 100 * edge[kZncc11].argmin_within_1px,
                100 * edge[kZncc5].argmin_within_1px, 100 * flat[kZncc11].argmin_within_1px,
                100 * flat[kZncc5].argmin_within_1px);
  int best = kZncc5;
  for (int l = kZncc5; l <= kZncc11; ++l)
    if (all[l].argmin_within_1px > all[best].argmin_within_1px) best = l;
  Tally multi;
  multi.Add(Within1(all[ms]), Within1(all[best]));
  multi.Add(Minima(all[best]), Minima(all[ms]));
  multi.Add(Basin(all[ms]), Basin(all[best]));
  out << Format("8. *The multi-scale patches (5, 5, 7, 9 on 4 scales) \"greatly increase the accuracy and "
                "robustness\"*: %s: against the most accurate single size (%s), zncc_ms is within 1 px for "
                "%.1f %% vs %.1f %% (zncc_ms is %s it), has %.2f vs %.2f local minima per curve and a %.2f vs %.2f px "
                "basin.\n",
                multi.Verdict().c_str(), Name(best).c_str(), 100 * all[ms].argmin_within_1px,
                100 * all[best].argmin_within_1px, Relation(Within1(all[ms]), Within1(all[best])).c_str(),
                all[ms].mean_local_minima, all[best].mean_local_minima, all[ms].basin_width_px,
                all[best].basin_width_px);
  // Below half a pixel the GT quantum no longer limits the 1 px figures (KITTI's x256 GT).
  const double quantum = 1.0 / run.gt_scale;
  if (quantum >= 0.5) {
    out << Format("\nNot tested here: sub-pixel accuracy (the GT is quantised to %g px at full size, %g px at scale "
                  "%g), and anything about training a network (these are per-pixel curves of the losses, not "
                  "training runs).\n",
                  quantum, quantum * run.scale, run.scale);
  } else {
    out << Format("\nThe GT is quantised to %g px at full size, so it does not limit the 1 px figures. Not tested "
                  "here: anything about training a network (these are per-pixel curves of the losses, not "
                  "training runs).\n",
                  quantum);
  }
  Close(out, path);
}

}  // namespace zdepth
