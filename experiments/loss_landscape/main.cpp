// Loss landscape of the paper's Figure "l1_zncc": the photometric L1 loss and the
// patch-based ZNCC losses (Eq. 3-4, patch sizes 5..11 and the multi-scale 5, 5, 7, 9)
// of one pixel as functions of its disparity, evaluated through the Ceres functors of
// cost_functions/, and statistics of those curves over many pixels with known GT.
//
//   curve mode:  loss_landscape --x 300 --y 200
//                -> <out>/curve_300_200.csv, curve_300_200.png
//   stats mode:  loss_landscape --stats [--pixels 2000 --seed 1]
//                -> <out>/stats.json, summary.md, pixels.csv and three representative
//                   curves (curve_<x>_<y>.csv/png)
//   pooled stats over KITTI 2015 pairs:
//                loss_landscape --stats --kitti2015_dir <world>/kitti2015 --pairs 20 --pixels 1000
//                -> the same files, the statistics pooled over the pairs' pixels
//                   (src/landscape/pooled_landscape.h), the curves in <out>/<id>/
//
// flags -> validate -> load -> evaluate -> report.

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "experiments/loss_landscape/curve_report.h"
#include "experiments/loss_landscape/representative.h"
#include "experiments/loss_landscape/stats_report.h"
#include "src/io/stereo_pair.h"
#include "src/landscape/disparity_sweep.h"
#include "src/landscape/landscape_statistics.h"
#include "src/landscape/kitti2015_pairs.h"
#include "src/landscape/loss_curves.h"
#include "src/landscape/pooled_landscape.h"

DEFINE_string(left, "data/middlebury/aloe/aloeL.jpg", "Left view of the rectified stereo pair.");
DEFINE_string(right, "data/middlebury/aloe/aloeR.jpg", "Right view.");
DEFINE_string(gt, "data/middlebury/aloe/aloeGT.png",
              "Left-view GT disparity (0 = unknown); empty for none. Needed by --stats and by the "
              "default --d_max.");
DEFINE_double(gt_scale, 1.0, "Stored GT value per pixel of full-size disparity (Middlebury 8-bit: 1).");
DEFINE_double(scale, 0.5, "Image scale in (0, 1]; the GT is rescaled with it.");
DEFINE_string(out, "results/loss_landscape", "Output folder (created if missing).");
DEFINE_int32(x, -1, "Curve mode: pixel column at the loaded scale.");
DEFINE_int32(y, -1, "Curve mode: pixel row at the loaded scale.");
DEFINE_double(d_min, 0.0, "Sweep start, px at the loaded scale.");
DEFINE_double(d_max, -1.0, "Sweep end, px at the loaded scale; < 0: the image's max GT disparity + --margin.");
DEFINE_double(d_step, 0.25, "Sweep step, px.");
DEFINE_double(margin, 8.0, "Added to the max GT disparity for the default --d_max, px.");
DEFINE_bool(stats, false, "Statistics mode: curves of --pixels random pixels with known GT.");
DEFINE_int32(pixels, 2000, "Stats mode: number of pixels drawn.");
DEFINE_int32(seed, 1, "Stats mode: seed of the pixel draw (std::mt19937).");
DEFINE_int32(border, 32,
             "Stats mode: pixels drawn at least this far from every edge; 32 keeps the coarsest "
             "multi-scale patch (9 px at 1/8, radius 4 x 8) inside the image.");
DEFINE_int32(texture_window, 9, "Window (odd) of the mean gradient magnitude that defines texture.");
DEFINE_int32(edge_window, 11, "Window (odd) of the GT disparity range that defines depth-edge pixels.");
DEFINE_double(edge_range, 3.0, "A pixel is a depth edge if the GT range in its window is >= this, px.");
DEFINE_bool(representative_curves, true,
            "Stats mode: also write the curves of the three representative pixels.");
DEFINE_string(kitti2015_dir, "",
              "Stats mode over KITTI 2015 pairs: the folder holding training/{image_2,image_3,disp_noc_0}; "
              "replaces --left/--right/--gt (GT scale 256).");
DEFINE_int32(pairs, 20, "With --kitti2015_dir: number of pairs, evenly spaced over the sorted ids.");
DEFINE_int32(threads, 0, "OpenMP threads; 0 = the OpenMP default (all cores).");

namespace zdepth {
namespace {

bool FlagGiven(const char* name) { return !google::GetCommandLineFlagInfoOrDie(name).is_default; }

void CheckOddWindow(const char* flag, int value) {
  if (value < 1 || value % 2 == 0 || value > 101) {
    throw InputError(std::string("--") + flag + " " + std::to_string(value) + " must be odd, in [1, 101]");
  }
}

// Everything that can be checked before loading the images.
void ValidateFlags() {
  if (!FLAGS_kitti2015_dir.empty()) {
    if (!FLAGS_stats) throw InputError("--kitti2015_dir needs --stats");
    for (const char* flag : {"left", "right", "gt", "gt_scale"}) {
      if (FlagGiven(flag)) throw InputError(std::string("--kitti2015_dir replaces --") + flag + "; give one or the other");
    }
  } else if (FlagGiven("pairs")) {
    throw InputError("--pairs needs --kitti2015_dir");
  }
  const bool curve = FlagGiven("x") || FlagGiven("y");
  if (curve && FLAGS_stats) throw InputError("choose one mode: --x/--y (curve) or --stats, not both");
  if (!curve && !FLAGS_stats) throw InputError("nothing to do: give --x and --y (curve mode) or --stats");
  if (curve && !(FlagGiven("x") && FlagGiven("y"))) throw InputError("curve mode needs both --x and --y");
  if (FLAGS_stats && FLAGS_gt.empty()) throw InputError("--stats needs ground truth: give --gt");
  if (FLAGS_gt.empty() && FLAGS_d_max < 0.0) throw InputError("without --gt, give the sweep end --d_max");
  if (!(FLAGS_margin >= 0.0) || !std::isfinite(FLAGS_margin)) throw InputError("--margin must be >= 0");
  if (FLAGS_pixels < 3) throw InputError("--pixels " + std::to_string(FLAGS_pixels) + " must be at least 3");
  if (FLAGS_seed < 0) throw InputError("--seed must be >= 0");
  if (FLAGS_border < 0) throw InputError("--border must be >= 0");
  if (FLAGS_threads < 0) throw InputError("--threads must be >= 0");
  if (!(FLAGS_edge_range > 0.0) || !std::isfinite(FLAGS_edge_range)) throw InputError("--edge_range must be > 0");
  CheckOddWindow("texture_window", FLAGS_texture_window);
  CheckOddWindow("edge_window", FLAGS_edge_window);
}

SweepRequest SweepFlags() {
  SweepRequest request;
  request.d_min = FLAGS_d_min;
  request.d_max = FLAGS_d_max;
  request.step = FLAGS_d_step;
  request.margin = FLAGS_margin;
  return request;
}

DrawOptions DrawFlags() {
  DrawOptions draw;
  draw.pixels = FLAGS_pixels;
  draw.seed = static_cast<uint32_t>(FLAGS_seed);
  draw.border = FLAGS_border;
  draw.neighbourhood.texture_window = FLAGS_texture_window;
  draw.neighbourhood.edge_window = FLAGS_edge_window;
  return draw;
}

// Prints every tenth of `total` once.
class Progress {
 public:
  void operator()(int done, int total) {
    const int tenth = 10 * done / total;
    if (tenth > reported_) {
      reported_ = tenth;
      std::printf("  %3d %% (%d / %d pixels)\n", 10 * tenth, done, total);
      std::fflush(stdout);
    }
  }

 private:
  int reported_ = 0;
};

std::string CommandLine(int argc, char** argv) {
  std::string s = std::filesystem::path(argv[0]).filename().string();
  for (int i = 1; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

void RunCurve(const StereoPair& pair, const LandscapeImages& images, const DisparitySweep& sweep) {
  CurveRequest request;
  request.x = FLAGS_x;
  request.y = FLAGS_y;
  request.gt = pair.has_gt() ? pair.gt.at(0, FLAGS_y, FLAGS_x) : 0.0;
  request.image_name = pair.name;
  WriteCurveReport(images, sweep, request, FLAGS_out);
}

StatsRun RunFlags(const DisparitySweep& sweep, const std::string& command, double seconds) {
  StatsRun run;
  run.pixels = FLAGS_pixels;
  run.seed = static_cast<uint32_t>(FLAGS_seed);
  run.sweep = sweep;
  run.border = FLAGS_border;
  run.neighbourhood = DrawFlags().neighbourhood;
  run.edge_range = FLAGS_edge_range;
  run.command = command;
  run.seconds = seconds;
  run.threads = omp_get_max_threads();
  return run;
}

// images_of(record) gives the views a representative's curve is drawn from, and
// folder_of(record) the subfolder of --out ("" for --out itself) its files go to.
void WriteStatsFiles(const StatsRun& run, const std::vector<PixelRecord>& records,
                     const std::function<const LandscapeImages&(const PixelRecord&)>& images_of,
                     const std::function<std::string(const PixelRecord&)>& folder_of) {
  std::vector<Representative> chosen;
  if (FLAGS_representative_curves) chosen = ChooseRepresentatives(records, FLAGS_edge_range);
  std::vector<std::string> curves;
  for (const Representative& rep : chosen) {
    const PixelRecord& r = records[rep.record];
    std::printf("%s:\n", rep.role.c_str());
    const std::string folder = folder_of(r);
    const std::string out = folder.empty() ? FLAGS_out : FLAGS_out + "/" + folder;
    std::filesystem::create_directories(out);
    const std::string name = run.pair_names.empty() ? run.image : run.pair_names[r.pair];
    const std::string png = WriteCurveReport(images_of(r), run.sweep, {r.site.x, r.site.y, r.site.gt, rep.role, name},
                                             out);
    const std::string file = std::filesystem::path(png).filename().string();
    curves.push_back(folder.empty() ? file : folder + "/" + file);
  }
  WriteStatsJson(FLAGS_out + "/stats.json", run, records);
  WritePixelsCsv(FLAGS_out + "/pixels.csv", records, run.pair_names);
  WriteSummary(FLAGS_out + "/summary.md", run, records, chosen, curves);
  std::printf("stats: wrote %s/stats.json, summary.md, pixels.csv\n", FLAGS_out.c_str());
}

void RunStats(const StereoPair& pair, const LandscapeImages& images, const DisparitySweep& sweep,
              const std::string& command) {
  std::printf("stats: %d pixels, %d disparities each (%.2f..%.2f step %.2f), %d threads\n", FLAGS_pixels,
              sweep.count, sweep.d_min, sweep.d_last(), sweep.step, omp_get_max_threads());
  Progress progress;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<PixelRecord> records = AnalysePair(pair, images, sweep, DrawFlags(), 0, std::ref(progress));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("stats: curves evaluated in %.1f s\n", seconds);
  StatsRun run = RunFlags(sweep, command, seconds);
  run.image = pair.name;
  run.scale = pair.scale;
  run.gt_scale = FLAGS_gt_scale;
  WriteStatsFiles(
      run, records, [&images](const PixelRecord&) -> const LandscapeImages& { return images; },
      [](const PixelRecord&) { return std::string(); });
}

// "<parent>/<folder>" of the KITTI folder, e.g. synthetic_kitti/kitti2015.
std::string FolderLabel(const std::string& dir) {
  std::filesystem::path p = std::filesystem::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  const std::string parent = p.parent_path().filename().string();
  return parent.empty() ? p.filename().string() : parent + "/" + p.filename().string();
}

void RunPooledStats(const std::string& command) {
  const Kitti2015Selection selection = SelectKitti2015Pairs(FLAGS_kitti2015_dir, FLAGS_pairs, FLAGS_scale);
  std::printf("stats: %d pairs of the %zu in %s, %d pixels each, %d threads\n", FLAGS_pairs, selection.available,
              selection.gt_folder.c_str(), FLAGS_pixels, omp_get_max_threads());
  int current = -1;
  Progress progress;
  const auto report = [&](int pair, int done, int total) {
    if (pair != current) {
      current = pair;
      progress = Progress();
      std::printf("pair %d / %zu: %s\n", pair + 1, selection.pairs.size(), selection.pairs[pair].name.c_str());
    }
    progress(done, total);
  };
  const auto start = std::chrono::steady_clock::now();
  const PooledLandscape pooled = AnalysePooled(selection.pairs, SweepFlags(), DrawFlags(), report);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("stats: %zu curves of %d disparities each (%.2f..%.2f step %.2f) evaluated in %.1f s\n",
              pooled.records.size(), pooled.sweep.count, pooled.sweep.d_min, pooled.sweep.d_last(),
              pooled.sweep.step, seconds);

  StatsRun run = RunFlags(pooled.sweep, command, seconds);
  run.image = FolderLabel(FLAGS_kitti2015_dir) + " (" + std::to_string(selection.pairs.size()) + " pairs)";
  run.scale = FLAGS_scale;
  run.gt_scale = kKitti2015GtScale;
  run.pixels = static_cast<int>(pooled.records.size());
  run.pixels_per_pair = FLAGS_pixels;
  run.pairs_available = selection.available;
  run.pair_source = selection.gt_folder;
  for (const NamedPair& p : selection.pairs) run.pair_names.push_back(p.name);
  // The views of a representative's pair, loaded when its curve is drawn.
  int loaded = -1;
  LandscapeImages images;
  const auto images_of = [&](const PixelRecord& r) -> const LandscapeImages& {
    if (r.pair != loaded) {
      const StereoPair pair = LoadStereoPair(selection.pairs[r.pair].options);
      images = LandscapeImages::FromPair(pair.left, pair.right);
      loaded = r.pair;
    }
    return images;
  };
  WriteStatsFiles(run, pooled.records, images_of, [&](const PixelRecord& r) { return run.pair_names[r.pair]; });
}

void CreateOutputFolder() {
  std::error_code ec;
  std::filesystem::create_directories(FLAGS_out, ec);
  if (ec) throw InputError("cannot create output folder '" + FLAGS_out + "': " + ec.message());
}

int Run(int argc, char** argv, const std::string& command) {
  if (argc > 1) throw InputError(std::string("unexpected argument '") + argv[1] + "' (flags start with --)");
  ValidateFlags();
  if (FLAGS_threads > 0) omp_set_num_threads(FLAGS_threads);
  if (!FLAGS_kitti2015_dir.empty()) {
    CreateOutputFolder();
    RunPooledStats(command);
    return 0;
  }
  StereoPairOptions options;
  options.left_path = FLAGS_left;
  options.right_path = FLAGS_right;
  options.gt_path = FLAGS_gt;
  options.gt_scale = FLAGS_gt_scale;
  options.scale = FLAGS_scale;
  const StereoPair pair = LoadStereoPair(options);
  const LandscapeImages images = LandscapeImages::FromPair(pair.left, pair.right);
  const DisparitySweep sweep = SweepFor(SweepFlags(), MaxKnownGt(pair.gt));
  if (!FLAGS_stats) CheckPixelInside(FLAGS_x, FLAGS_y, images.width(), images.height());
  CreateOutputFolder();
  if (FLAGS_stats) {
    RunStats(pair, images, sweep, command);
  } else {
    RunCurve(pair, images, sweep);
  }
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("loss landscape of L1 vs ZNCC: --x X --y Y (one pixel) or --stats");
  const std::string command = zdepth::CommandLine(argc, argv);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    return zdepth::Run(argc, argv, command);
  } catch (const zdepth::InputError& e) {
    std::fprintf(stderr, "loss_landscape: error: %s\n", e.what());
    return 1;
  }
}
