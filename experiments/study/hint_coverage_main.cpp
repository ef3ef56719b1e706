// Does the Depth Hints term (src/losses/hint_loss.h) supervise the thin structures at all?
// Issue 25: a net trained with the per-image optimiser's hints resolves none of the poles,
// trunks and far cars, on its own training frames too, while the hints resolve a third. On
// frames of a list, at the nets' input size and as the trainer's loader sees them
// (StereoDataset::Load), this counts, over the narrow-foreground pixels and over all pixels
// of the left view:
//   hint near GT   the hint within KITTI's D1 rule of the GT (|e| < 3 px at the GT's width or
//                  < 5 % of the GT)
//   net near GT    the net's prediction the same
//   supervised     the term's mask m (the hint's appearance terms lower than the net's)
// and the mask's share among the pixels where the hint is near the GT and the net is not (the
// pixels the hints could teach) and where the hint is not.
//
//   hint_coverage --data_path data/synthetic_kitti --filenames_file results/study/lists/train_frames.txt
//       --hints L.npy --predictions P.npy --thin T.npy --gt G.npy --out DIR
//
// L: the left hints (depth_hints --left_out); P: the net's predict stack of the list; T and G:
// local_descent --weights_out (narrow-foreground pixels weighted > 1) and --gt_out of the
// list at the same size. Writes DIR/summary.md and summary.csv.
// flags -> validate -> load the stacks -> per frame: load the pair, mask, count -> write.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "src/data/stereo_dataset.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"
#include "src/losses/hint_loss.h"
#include "src/losses/stereo_pyramid.h"

DEFINE_string(data_path, "", "Data root of the list.");
DEFINE_string(filenames_file, "", "The frames, '<left> <right>' per line (the stacks' order).");
DEFINE_string(hints, "", "N x H x W left hints, width fractions (depth_hints --left_out).");
DEFINE_string(predictions, "", "N x H x W: the net's disparities of the list (predict's disparities.npy).");
DEFINE_string(thin, "", "N x H x W: > 1 on the narrow-foreground pixels (local_descent --weights_out).");
DEFINE_string(gt, "", "N x H x W: the GT, width fractions, 0 = unknown (local_descent --gt_out).");
DEFINE_int32(gt_width, 1242, "The GT's width in px, for D1's 3 px.");
DEFINE_double(w_p, 0.5, "w_p of the training loss (0 for l1).");
DEFINE_double(w_v, 1.0, "w_v of the training loss.");
DEFINE_string(out, "", "Output folder.");

namespace zdepth {
namespace {

struct Counts {
  double pixels = 0, hint_near = 0, net_near = 0, supervised = 0;
  double teachable = 0, teachable_supervised = 0;  // hint near the GT, the net not
  double hint_far = 0, hint_far_supervised = 0;
};

bool NearGt(float e, float g) {
  const double error = std::abs(static_cast<double>(e) - g);
  return error * FLAGS_gt_width < 3.0 || error < 0.05 * g;
}

kitti::NpyFloatStack ReadStack(const std::string& flag, const std::string& path, int count) {
  if (!std::filesystem::exists(path)) throw InputError(flag + " '" + path + "': no such file");
  kitti::NpyFloatStack s = kitti::ReadNpyFloatStack(path);
  if (s.count != count) throw InputError(flag + " '" + path + "' has " + std::to_string(s.count) + " maps, the list " + std::to_string(count));
  return s;
}

void Write(const Counts& thin, const Counts& all, int frames) {
  std::filesystem::create_directories(FLAGS_out);
  std::ofstream csv(FLAGS_out + "/summary.csv");
  csv << "pixels,count,hint_near_gt,net_near_gt,supervised,teachable,supervised_of_teachable,hint_far,supervised_of_hint_far\n";
  std::ofstream md(FLAGS_out + "/summary.md");
  md << "# Where the Depth Hints term supervises\n\n"
     << frames << " frames of `" << FLAGS_filenames_file << "`, the left view at the nets' input size. Near GT: "
     << "KITTI's D1 rule (< 3 px at " << FLAGS_gt_width << " px or < 5 %). Supervised: the term's mask "
     << "(`src/losses/hint_loss.h`: the hint's per-pixel appearance terms, w_p " << FLAGS_w_p << " and w_v "
     << FLAGS_w_v << ", lower than the net's). Teachable: the hint near the GT and the net not. Made by "
     << "`hint_coverage --hints " << FLAGS_hints << " --predictions " << FLAGS_predictions << "`.\n\n"
     << "| pixels | count | hint near GT | net near GT | supervised | teachable | supervised of teachable | "
        "supervised where the hint is not near GT |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[300];
  for (const auto& [name, c] : {std::pair<const char*, const Counts&>{"narrow foreground", thin}, {"all", all}}) {
    auto pct = [](double a, double b) { return b > 0 ? 100.0 * a / b : NAN; };
    std::snprintf(line, sizeof(line), "%s,%.0f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", name, c.pixels,
                  pct(c.hint_near, c.pixels), pct(c.net_near, c.pixels), pct(c.supervised, c.pixels),
                  pct(c.teachable, c.pixels), pct(c.teachable_supervised, c.teachable), pct(c.hint_far, c.pixels),
                  pct(c.hint_far_supervised, c.hint_far));
    csv << line;
    // A share of no pixels (the GT hints are never far from the GT) is a dash.
    auto cell = [&](double a, double b) {
      char text[32];
      std::snprintf(text, sizeof(text), "%.1f %%", pct(a, b));
      return b > 0 ? std::string(text) : std::string("-");
    };
    md << "| " << name << " | " << static_cast<long long>(c.pixels) << " | " << cell(c.hint_near, c.pixels) << " | "
       << cell(c.net_near, c.pixels) << " | " << cell(c.supervised, c.pixels) << " | " << cell(c.teachable, c.pixels)
       << " | " << cell(c.teachable_supervised, c.teachable) << " | " << cell(c.hint_far_supervised, c.hint_far)
       << " |\n";
  }
}

int Run() {
  if (FLAGS_data_path.empty() || FLAGS_filenames_file.empty() || FLAGS_hints.empty() || FLAGS_predictions.empty() ||
      FLAGS_thin.empty() || FLAGS_gt.empty() || FLAGS_out.empty())
    throw InputError("need --data_path, --filenames_file, --hints, --predictions, --thin, --gt and --out");
  const StereoDataset dataset = StereoDataset::Open(FLAGS_data_path, FLAGS_filenames_file);
  const int n = dataset.size();
  const kitti::NpyFloatStack hints = ReadStack("--hints", FLAGS_hints, n);
  const kitti::NpyFloatStack net = ReadStack("--predictions", FLAGS_predictions, n);
  const kitti::NpyFloatStack thin = ReadStack("--thin", FLAGS_thin, n);
  const kitti::NpyFloatStack gt = ReadStack("--gt", FLAGS_gt, n);
  const int w = hints.width, h = hints.height;
  for (const kitti::NpyFloatStack* s : {&net, &thin, &gt})
    if (s->width != w || s->height != h) throw InputError("the stacks differ in size; all must be the hints' " +
                                                          std::to_string(w) + "x" + std::to_string(h));
  StereoLossOptions options;
  options.weights.pm = FLAGS_w_p;
  options.weights.vr = FLAGS_w_v;
  const std::size_t plane = static_cast<std::size_t>(w) * h;
  Counts on_thin, on_all;
  std::vector<std::uint8_t> mask(plane);
  for (int i = 0; i < n; ++i) {
    const StereoSample s = dataset.Load(i, w, h);
    const StereoPyramid pyramid = BuildStereoPyramid(s.left, s.right);
    const float* hint = hints.data.data() + i * plane;
    const float* d = net.data.data() + i * plane;
    HintMask(pyramid, View::kLeft, d, hint, options, mask.data());
    for (std::size_t k = 0; k < plane; ++k) {
      const float g = gt.data[i * plane + k];
      if (!(g > 0.0f)) continue;
      const bool hint_near = NearGt(hint[k], g), net_near = NearGt(d[k], g);
      for (Counts* c : {&on_all, thin.data[i * plane + k] > 1.0f ? &on_thin : nullptr}) {
        if (c == nullptr) continue;
        c->pixels += 1;
        c->hint_near += hint_near;
        c->net_near += net_near;
        c->supervised += mask[k];
        if (hint_near && !net_near) c->teachable += 1, c->teachable_supervised += mask[k];
        if (!hint_near) c->hint_far += 1, c->hint_far_supervised += mask[k];
      }
    }
    std::printf("[%d/%d] %s\n", i + 1, n, dataset.LeftPath(i).c_str());
  }
  Write(on_thin, on_all, n);
  std::printf("hint_coverage: wrote %s/summary.md\n", FLAGS_out.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  gflags::SetUsageMessage("hint_coverage --data_path ROOT --filenames_file LIST --hints L.npy --predictions P.npy --thin T.npy --gt G.npy --out DIR");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  try {
    if (argc > 1) throw zdepth::InputError(std::string("unexpected argument '") + argv[1] + "'");
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hint_coverage: error: %s\n", e.what());
    return 1;
  }
}
