// The training loss of whole disparity fields on KITTI 2015 pairs of a world, for the three
// losses of the study (zncc, l1, ssim_l1): uniform fields d = c of the width against c, and
// the GT field (src/landscape/uniform_disparity_profile.h). It answers where the first
// gradient steps take a network whose untrained output is ~0.15 of the width everywhere.
//
//   uniform_disparity_loss --kitti2015_dir <world>/kitti2015 --pairs 20 --out DIR
//   -> DIR/profile.csv  (c, then per loss the pair-mean L_total and its terms)
//      DIR/pairs.csv    (per pair and loss: L_total at the GT field, the best uniform c,
//                        the slope dL/dc at --init)
//      DIR/profile.png  (one panel per loss: mean L_total against c, the GT field's loss,
//                        markers at --init and at the pairs' median GT disparity)
//      DIR/summary.md
//
// flags -> validate -> load -> evaluate -> report.

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <opencv2/imgcodecs.hpp>

#include "src/image/pyramid.h"
#include "src/io/disparity_png.h"
#include "src/io/stereo_pair.h"
#include "src/landscape/kitti2015_pairs.h"
#include "src/landscape/uniform_disparity_profile.h"
#include "src/plot/line_plot.h"

DEFINE_string(kitti2015_dir, "", "Folder holding training/{image_2,image_3,disp_occ_0} (a world's kitti2015/).");
DEFINE_int32(pairs, 20, "Pairs, evenly spaced over the sorted ids (src/landscape/kitti2015_pairs.h).");
DEFINE_int32(input_width, 256, "Network input width: both views are area-resized to it, as train does.");
DEFINE_int32(input_height, 128, "Network input height.");
DEFINE_double(c_max, 0.3, "Sweep end, width fraction (0.3: the heads' sigmoid bound).");
DEFINE_double(c_step, 0.005, "Sweep step, width fraction.");
DEFINE_double(init, 0.15, "The untrained network's disparity, width fraction (0.3 sigmoid(0)).");
DEFINE_string(out, "results/uniform_disparity_loss", "Output folder (created if missing).");
DEFINE_int32(threads, 0, "OpenMP threads; 0 = the OpenMP default.");

namespace zdepth {
namespace {

void ValidateFlags(int argc, char** argv) {
  if (argc > 1) throw InputError(std::string("unexpected argument '") + argv[1] + "' (flags start with --)");
  if (FLAGS_kitti2015_dir.empty()) throw InputError("give --kitti2015_dir");
  if (FLAGS_pairs < 1) throw InputError("--pairs must be >= 1");
  if (FLAGS_input_width < 16 || FLAGS_input_height < 16 || FLAGS_input_width % 8 || FLAGS_input_height % 8)
    throw InputError("--input_width and --input_height must be multiples of 8, >= 16");
  if (!(FLAGS_c_step > 0.0) || !(FLAGS_c_max > FLAGS_c_step) || !std::isfinite(FLAGS_c_max))
    throw InputError("need 0 < --c_step < --c_max");
  if (!(FLAGS_init >= 0.0) || FLAGS_init > FLAGS_c_max) throw InputError("--init must be in [0, --c_max]");
  if (FLAGS_threads < 0) throw InputError("--threads must be >= 0");
}

struct PairInput {
  std::string name;
  Image left, right;
  std::vector<float> gt;  // (H, W) width fractions
};

// The dense GT (disp_occ_0: every pixel with a surface; 0 = sky, i.e. far) beside the
// selection's disp_noc_0, resized like the views; px of the original width -> fractions.
PairInput LoadPair(const NamedPair& pair) {
  PairInput in;
  in.name = pair.name;
  const Image left = LoadImageFile(pair.options.left_path, "left image");
  const Image right = LoadImageFile(pair.options.right_path, "right image");
  if (left.width != right.width || left.height != right.height)
    throw InputError("pair " + pair.name + ": the views differ in size");
  const std::filesystem::path noc(pair.options.gt_path);
  const std::string occ = (noc.parent_path().parent_path() / "disp_occ_0" / noc.filename()).string();
  const Image gt = ReadDisparityPng(occ);
  if (gt.width != left.width || gt.height != left.height)
    throw InputError("'" + occ + "' is " + std::to_string(gt.width) + "x" + std::to_string(gt.height) +
                     ", the views " + std::to_string(left.width) + "x" + std::to_string(left.height));
  const int w = FLAGS_input_width, h = FLAGS_input_height;
  in.left = ResizeArea(left, w, h);
  in.right = ResizeArea(right, w, h);
  const Image gt_small = ResizeArea(gt, w, h);
  in.gt.resize(gt_small.data.size());
  for (std::size_t k = 0; k < in.gt.size(); ++k) in.gt[k] = gt_small.data[k] / static_cast<float>(left.width);
  return in;
}

double Median(std::vector<float> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct PairResult {
  std::string name;
  double median_gt = 0;
  std::vector<UniformDisparityProfile> profiles;  // [loss]
};

// Central difference of L_total at sweep index i (one-sided at the ends).
double Slope(const std::vector<double>& curve, const std::vector<double>& c, int i) {
  const int a = std::max(0, i - 1), b = std::min(static_cast<int>(c.size()) - 1, i + 1);
  return (curve[b] - curve[a]) / (c[b] - c[a]);
}

std::vector<double> Totals(const UniformDisparityProfile& p) {
  std::vector<double> t;
  for (const LossTerms& l : p.uniform) t.push_back(l.total);
  return t;
}

int NearestIndex(const std::vector<double>& c, double value) {
  return std::min(static_cast<int>(std::lround(value / FLAGS_c_step)), static_cast<int>(c.size()) - 1);
}

void WriteProfileCsv(const std::vector<PairResult>& results, const std::vector<NamedLoss>& losses,
                     const std::vector<double>& c) {
  std::ofstream f(FLAGS_out + "/profile.csv");
  f << "c";
  for (const NamedLoss& l : losses)
    for (const char* t : {"total", "pm", "vr", "ssim", "ds", "dc"}) f << "," << l.name << "_" << t;
  f << "\n";
  for (std::size_t i = 0; i < c.size(); ++i) {
    f << c[i];
    for (std::size_t k = 0; k < losses.size(); ++k) {
      double s[6] = {0, 0, 0, 0, 0, 0};
      for (const PairResult& r : results) {
        const LossTerms& t = r.profiles[k].uniform[i];
        const double v[6] = {t.total, t.pm, t.vr, t.ssim, t.ds, t.dc};
        for (int j = 0; j < 6; ++j) s[j] += v[j] / results.size();
      }
      for (double v : s) f << "," << v;
    }
    f << "\n";
  }
}

struct LossSummary {
  std::vector<double> mean;  // pair-mean L_total over the sweep
  double gt = 0;             // pair-mean L_total of the GT field
  int pairs_towards = 0;     // pairs whose slope at init is > 0 (descent lowers d, towards the GT)
  int pairs_better_gt = 0;   // pairs whose GT field beats every uniform field
  double slope = 0;          // of the mean curve at init
  int stop = 0;              // where descent on the mean curve from init stops
};

int main_impl(int argc, char** argv, const std::string& command) {
  ValidateFlags(argc, argv);
  if (FLAGS_threads > 0) omp_set_num_threads(FLAGS_threads);
  const auto start = std::chrono::steady_clock::now();
  const Kitti2015Selection selection = SelectKitti2015Pairs(FLAGS_kitti2015_dir, FLAGS_pairs, 1.0);
  std::error_code ec;
  std::filesystem::create_directories(FLAGS_out, ec);
  if (ec) throw InputError("cannot create output folder '" + FLAGS_out + "': " + ec.message());
  const std::vector<NamedLoss> losses = StudyLosses();
  const std::vector<double> c = UniformSweep(FLAGS_c_max, FLAGS_c_step);
  const int init = NearestIndex(c, FLAGS_init);

  std::vector<PairResult> results;
  for (const NamedPair& pair : selection.pairs) {
    const PairInput in = LoadPair(pair);
    PairResult r;
    r.name = in.name;
    r.median_gt = Median(in.gt);
    r.profiles = ProfilePair(in.left, in.right, in.gt, c, losses);
    results.push_back(std::move(r));
    std::printf("  pair %zu / %zu (%s)\n", results.size(), selection.pairs.size(), in.name.c_str());
    std::fflush(stdout);
  }

  std::vector<LossSummary> summary(losses.size());
  std::ofstream pairs_csv(FLAGS_out + "/pairs.csv");
  pairs_csv << "pair,median_gt,loss,gt_total,best_c,best_total,slope_at_init\n";
  for (std::size_t k = 0; k < losses.size(); ++k) {
    LossSummary& s = summary[k];
    s.mean.assign(c.size(), 0.0);
    for (const PairResult& r : results) {
      const std::vector<double> t = Totals(r.profiles[k]);
      for (std::size_t i = 0; i < c.size(); ++i) s.mean[i] += t[i] / results.size();
      s.gt += r.profiles[k].gt.total / results.size();
      const int best = static_cast<int>(std::min_element(t.begin(), t.end()) - t.begin());
      const double slope = Slope(t, c, init);
      s.pairs_towards += slope > 0.0;
      s.pairs_better_gt += r.profiles[k].gt.total < t[best];
      pairs_csv << r.name << "," << r.median_gt << "," << losses[k].name << "," << r.profiles[k].gt.total << ","
                << c[best] << "," << t[best] << "," << slope << "\n";
    }
    s.slope = Slope(s.mean, c, init);
    s.stop = DescendFrom(s.mean, init);
  }
  WriteProfileCsv(results, losses, c);

  std::vector<float> medians;
  for (const PairResult& r : results) medians.push_back(static_cast<float>(r.median_gt));
  const double median_gt = Median(medians);
  std::vector<PlotPanel> panels;
  for (std::size_t k = 0; k < losses.size(); ++k) {
    PlotPanel p;
    p.title = losses[k].name + ": L_total of d = c (mean of " + std::to_string(results.size()) + " pairs)";
    p.x_label = "c (fraction of the width)";
    p.y_label = "L_total";
    p.series.push_back({"uniform d = c", c, summary[k].mean, SeriesColour(0), 2, true});
    p.series.push_back({"GT field", {c.front(), c.back()}, {summary[k].gt, summary[k].gt}, SeriesColour(1), 1, false});
    p.markers.push_back({FLAGS_init, "init", SeriesColour(2)});
    p.markers.push_back({median_gt, "GT median", SeriesColour(3)});
    panels.push_back(p);
  }
  cv::imwrite(FLAGS_out + "/profile.png", DrawPanelsSideBySide(panels, 520, 400));

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ofstream md(FLAGS_out + "/summary.md");
  md << "# Training loss of uniform disparity fields: where training starts\n\n"
     << "Made by `" << command << "` (" << results.size() << " pairs of " << selection.available << ", "
     << FLAGS_input_width << "x" << FLAGS_input_height << " as the network sees them; sweep c = 0.."
     << FLAGS_c_max << " step " << FLAGS_c_step << "; " << static_cast<int>(seconds) << " s).\n\n"
     << "Each loss is the trainer's L_total (every scale, both views; width units) of a disparity field. "
     << "`uniform d = c`: the same disparity c (fraction of the width) at every pixel of both views; "
     << "`GT field`: the left GT (disp_occ_0, resized), the right one by forward warping. "
     << "The untrained DepthNet outputs about " << FLAGS_init << " everywhere (0.3 sigmoid(0)); "
     << "the pairs' median GT disparity is " << median_gt << " of the width. A positive slope dL/dc at the "
     << "init means gradient descent first lowers the disparity, towards the GT.\n\n"
     << "| loss | L at GT field | best uniform c | L there | L at init | slope dL/dc at init | pairs with slope > 0 | "
        "descent from init stops at c | L there | pairs where GT beats every uniform |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t k = 0; k < losses.size(); ++k) {
    const LossSummary& s = summary[k];
    const int best = static_cast<int>(std::min_element(s.mean.begin(), s.mean.end()) - s.mean.begin());
    char row[512];
    std::snprintf(row, sizeof row, "| %s | %.4f | %.3f | %.4f | %.4f | %+.4f | %d / %zu | %.3f | %.4f | %d / %zu |\n",
                  losses[k].name.c_str(), s.gt, c[best], s.mean[best], s.mean[init], s.slope, s.pairs_towards,
                  results.size(), c[s.stop], s.mean[s.stop], s.pairs_better_gt, results.size());
    md << row;
  }
  md << "\n![profile](profile.png)\n\nPer-pair figures: `pairs.csv`; the mean curves and terms: `profile.csv`.\n";
  std::printf("wrote %s/{profile.csv,pairs.csv,profile.png,summary.md} (%.0f s)\n", FLAGS_out.c_str(), seconds);
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("training loss of uniform disparity fields: --kitti2015_dir <world>/kitti2015");
  std::string command = "uniform_disparity_loss";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    return zdepth::main_impl(argc, argv, command);
  } catch (const zdepth::InputError& e) {
    std::fprintf(stderr, "uniform_disparity_loss: error: %s\n", e.what());
    return 1;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "uniform_disparity_loss: error: %s\n", e.what());
    return 1;
  }
}
