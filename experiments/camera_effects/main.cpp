// What each real-camera effect of the synthetic world (src/world/camera_effects.h, issue 25)
// does to a pair aligned by its ground truth. For worlds that share seed and geometry and
// differ in one effect, on their KITTI 2015 pairs (lossless PNG views, disp_noc_0):
//   l1       PhotometricL1Cost at the GT disparity (the view-reconstruction loss of a pixel)
//   zncc_ms  the paper's multi-scale ZnccPatchCost at the GT disparity (L_PM of a pixel)
//   wins     the share of pixels whose cost at the GT is below its cost at GT - 2 px and at
//            GT + 2 px: whether the loss still points at the right disparity
// through the functors of cost_functions/ (PixelLosses, src/landscape/loss_curves.h), on
// every stride-th pixel in x and y with a GT disparity and x - d inside the image.
//
//   camera_effects --worlds default=data/ce/default,vignetting=data/ce/vignetting,...  (one line)
//                  --pairs 10 --out results/camera_effects
//   -> OUT/effects.csv   one row per world: the means, the change against the first world
//      OUT/effects.png   one row per world of pair --figure_pair: left | right warped by the
//                        GT | 4 |left - warped| per channel (black where the right view is missing)
//      OUT/summary.md
//
// flags -> validate -> measure every world -> report.

#include <omp.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "src/image/cv_convert.h"
#include "src/image/horizontal_sampler.h"
#include "src/io/stereo_pair.h"
#include "src/landscape/kitti2015_pairs.h"
#include "src/landscape/loss_curves.h"

DEFINE_string(worlds, "", "Comma-separated name=folder of worlds (each with kitti2015/); the first is the reference.");
DEFINE_int32(pairs, 10, "KITTI 2015 pairs per world, evenly spaced over the sorted ids.");
DEFINE_int32(stride, 4, "Every stride-th pixel in x and y is measured.");
DEFINE_double(wrong_shift, 2.0, "The wrong disparities GT -/+ this many pixels of the 'wins' share.");
DEFINE_int32(figure_pair, 0, "Which selected pair the picture shows.");
DEFINE_double(figure_scale, 0.4, "Scale of the picture's panels.");
DEFINE_string(out, "results/camera_effects", "Output folder (created if missing).");
DEFINE_int32(threads, 0, "OpenMP threads; 0 = the OpenMP default.");

namespace zdepth {
namespace {

struct NamedWorld {
  std::string name, folder;
};

std::vector<NamedWorld> ParseWorlds(const std::string& text) {
  std::vector<NamedWorld> worlds;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw InputError("--worlds: '" + item + "' is not name=folder");
    worlds.push_back({item.substr(0, eq), item.substr(eq + 1)});
  }
  if (worlds.empty()) throw InputError("give --worlds name=folder[,name=folder...]");
  return worlds;
}

void ValidateFlags(int argc, char** argv) {
  if (argc > 1) throw InputError(std::string("unexpected argument '") + argv[1] + "' (flags start with --)");
  if (FLAGS_pairs < 1) throw InputError("--pairs must be >= 1");
  if (FLAGS_stride < 1) throw InputError("--stride must be >= 1");
  if (!(FLAGS_wrong_shift > 0.0 && FLAGS_wrong_shift < 64.0)) throw InputError("--wrong_shift must be in (0, 64)");
  if (FLAGS_figure_pair < 0 || FLAGS_figure_pair >= FLAGS_pairs) throw InputError("--figure_pair must be in [0, --pairs)");
  if (!(FLAGS_figure_scale > 0.0 && FLAGS_figure_scale <= 1.0)) throw InputError("--figure_scale must be in (0, 1]");
  if (FLAGS_threads < 0) throw InputError("--threads must be >= 0");
}

struct Measure {
  std::string name;
  int pairs = 0;
  long pixels = 0;
  double l1 = 0.0, zncc = 0.0;            // means at the GT
  double l1_wins = 0.0, zncc_wins = 0.0;  // shares in [0, 1]
};

struct Sums {
  double l1 = 0.0, zncc = 0.0, l1_wins = 0.0, zncc_wins = 0.0;
  long pixels = 0;
};

Sums MeasurePair(const StereoPair& pair) {
  const LandscapeImages images = LandscapeImages::FromPair(pair.left, pair.right);
  const int W = pair.left.width, H = pair.left.height;
  const double shift = FLAGS_wrong_shift;
  Sums total;
#pragma omp parallel
  {
    Sums s;
#pragma omp for schedule(dynamic, 1) nowait
    for (int y = 0; y < H; y += FLAGS_stride) {
      for (int x = 0; x < W; x += FLAGS_stride) {
        const double d = pair.gt.at(0, y, x);
        if (!(d > 0.0) || x - d - shift < 0.0 || x - d + shift > W - 1) continue;
        const PixelLosses losses(images, x, y);
        const auto at = losses.Evaluate(d), below = losses.Evaluate(d - shift), above = losses.Evaluate(d + shift);
        s.l1 += at[kL1];
        s.zncc += at[kZnccMultiScale];
        s.l1_wins += at[kL1] < below[kL1] && at[kL1] < above[kL1];
        s.zncc_wins += at[kZnccMultiScale] < below[kZnccMultiScale] && at[kZnccMultiScale] < above[kZnccMultiScale];
        ++s.pixels;
      }
    }
#pragma omp critical
    {
      total.l1 += s.l1;
      total.zncc += s.zncc;
      total.l1_wins += s.l1_wins;
      total.zncc_wins += s.zncc_wins;
      total.pixels += s.pixels;
    }
  }
  return total;
}

// left | right warped by the GT | 4 |left - warped|, at the figure scale, with the name.
cv::Mat FigureRow(const StereoPair& pair, const std::string& name) {
  const Image& left = pair.left;
  Image warped(left.width, left.height, left.channels), diff(left.width, left.height, left.channels);
  for (int y = 0; y < left.height; ++y)
    for (int x = 0; x < left.width; ++x) {
      const double d = pair.gt.at(0, y, x);
      const bool seen = d > 0.0 && x - d >= 0.0;
      for (int c = 0; c < left.channels; ++c) {
        const float w = seen ? Sample(pair.right, c, static_cast<double>(x) - d, y) : 0.0f;
        warped.at(c, y, x) = w;
        diff.at(c, y, x) = seen ? std::fmin(1.0f, 4.0f * std::fabs(left.at(c, y, x) - w)) : 0.0f;
      }
    }
  cv::Mat row;
  cv::hconcat(std::vector<cv::Mat>{ToMat8U(left), ToMat8U(warped), ToMat8U(diff)}, row);
  cv::resize(row, row, cv::Size(), FLAGS_figure_scale, FLAGS_figure_scale, cv::INTER_AREA);
  cv::putText(row, name, cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 3);
  cv::putText(row, name, cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1);
  return row;
}

Measure MeasureWorld(const NamedWorld& world, cv::Mat* figure_row) {
  const Kitti2015Selection selection = SelectKitti2015Pairs(world.folder + "/kitti2015", FLAGS_pairs, 1.0);
  Measure m;
  m.name = world.name;
  Sums sums;
  for (std::size_t i = 0; i < selection.pairs.size(); ++i) {
    const StereoPair pair = LoadStereoPair(selection.pairs[i].options);
    if (!pair.has_gt()) throw InputError(world.name + ": pair " + selection.pairs[i].name + " has no GT");
    const Sums s = MeasurePair(pair);
    sums.l1 += s.l1;
    sums.zncc += s.zncc;
    sums.l1_wins += s.l1_wins;
    sums.zncc_wins += s.zncc_wins;
    sums.pixels += s.pixels;
    if (static_cast<int>(i) == FLAGS_figure_pair) *figure_row = FigureRow(pair, world.name);
    ++m.pairs;
  }
  if (sums.pixels == 0) throw InputError(world.name + ": no pixel with a GT disparity");
  m.pixels = sums.pixels;
  m.l1 = sums.l1 / sums.pixels;
  m.zncc = sums.zncc / sums.pixels;
  m.l1_wins = sums.l1_wins / sums.pixels;
  m.zncc_wins = sums.zncc_wins / sums.pixels;
  return m;
}

double ChangePercent(double v, double reference) { return 100.0 * (v / reference - 1.0); }

void WriteCsv(const std::vector<Measure>& ms, const std::string& path) {
  std::ofstream f(path);
  f << "world,pairs,pixels,l1_at_gt,zncc_ms_at_gt,l1_change_pct,zncc_ms_change_pct,l1_gt_wins_pct,"
       "zncc_ms_gt_wins_pct\n";
  char buf[512];
  for (const Measure& m : ms) {
    std::snprintf(buf, sizeof buf, "%s,%d,%ld,%.6f,%.6f,%.2f,%.2f,%.2f,%.2f\n", m.name.c_str(), m.pairs, m.pixels,
                  m.l1, m.zncc, ChangePercent(m.l1, ms[0].l1), ChangePercent(m.zncc, ms[0].zncc), 100.0 * m.l1_wins,
                  100.0 * m.zncc_wins);
    f << buf;
  }
  if (!f) throw InputError("cannot write " + path);
}

void WriteSummary(const std::vector<Measure>& ms, const std::string& path) {
  std::ofstream f(path);
  f << "# Camera effects on a GT-aligned pair\n\n"
    << "Made by `build/experiments/camera_effects --worlds " << FLAGS_worlds << " --pairs " << FLAGS_pairs
    << " --stride " << FLAGS_stride << " --out " << FLAGS_out << "`. Costs of the left pixel at its GT disparity "
    << "(PhotometricL1Cost; the multi-scale ZnccPatchCost, L_PM), on every " << FLAGS_stride
    << "-th pixel with a GT; change against `" << ms[0].name << "`; 'GT wins': the cost at the GT is below "
    << "the costs at GT -/+ " << FLAGS_wrong_shift << " px. Picture: [effects.png](effects.png) (left | right "
    << "warped by the GT | 4 x |difference|).\n\n"
    << "| world | pixels | L1 at GT | change | ZNCC L_PM at GT | change | L1 GT wins | ZNCC GT wins |\n"
    << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  char buf[512];
  for (const Measure& m : ms) {
    std::snprintf(buf, sizeof buf, "| %s | %ld | %.4f | %+.1f %% | %.4f | %+.1f %% | %.1f %% | %.1f %% |\n",
                  m.name.c_str(), m.pixels, m.l1, ChangePercent(m.l1, ms[0].l1), m.zncc,
                  ChangePercent(m.zncc, ms[0].zncc), 100.0 * m.l1_wins, 100.0 * m.zncc_wins);
    f << buf;
  }
  if (!f) throw InputError("cannot write " + path);
}

int Run(int argc, char** argv) {
  ValidateFlags(argc, argv);
  const std::vector<NamedWorld> worlds = ParseWorlds(FLAGS_worlds);
  if (FLAGS_threads > 0) omp_set_num_threads(FLAGS_threads);
  std::filesystem::create_directories(FLAGS_out);
  std::vector<Measure> measures;
  std::vector<cv::Mat> rows;
  for (const NamedWorld& w : worlds) {
    cv::Mat row;
    measures.push_back(MeasureWorld(w, &row));
    rows.push_back(row);
    const Measure& m = measures.back();
    std::printf("camera_effects: %-20s %d pairs, %ld pixels: L1 %.4f (%+.1f %%), ZNCC %.4f (%+.1f %%), GT wins "
                "L1 %.1f %%, ZNCC %.1f %%\n",
                m.name.c_str(), m.pairs, m.pixels, m.l1, ChangePercent(m.l1, measures[0].l1), m.zncc,
                ChangePercent(m.zncc, measures[0].zncc), 100.0 * m.l1_wins, 100.0 * m.zncc_wins);
    std::fflush(stdout);
  }
  cv::Mat figure;
  cv::vconcat(rows, figure);
  const std::string png = FLAGS_out + "/effects.png";
  if (!cv::imwrite(png, figure, {cv::IMWRITE_PNG_COMPRESSION, 9})) throw InputError("cannot write " + png);
  WriteCsv(measures, FLAGS_out + "/effects.csv");
  WriteSummary(measures, FLAGS_out + "/summary.md");
  std::printf("camera_effects: wrote %s/{effects.csv,effects.png,summary.md}\n", FLAGS_out.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("what each camera effect of the world does to a GT-aligned pair (see the header)");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    return zdepth::Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "camera_effects: error: %s\n", e.what());
    return 1;
  }
}
