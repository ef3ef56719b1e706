// Draws the study's confidence figure, after the paper's "Confidence estimation results"
// figure (input, estimated depth, ZNCC loss, estimated confidence, overlay), from the output
// folders of two build/experiments/predict runs: per test frame the input, the dense GT,
// run A's and run B's depth (as disparity, one range per row), run A's L_PM = 1 -
// pm_confidence, its ConfidenceNet output and the overlay of that on the input
// (src/viz/confidence_figure.h).
//
//   build/experiments/confidence_figure --data_path WORLD --filenames_file WORLD/splits/test_files.txt
//       --run_a RUN_A/test --run_b RUN_B/test --label_a zncc --label_b ssim_l1 --out FIG.png
//
// flags -> validate -> load and draw -> write and report.

#include <cstdio>
#include <filesystem>
#include <string>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <opencv2/imgcodecs.hpp>

#include "src/io/integer_list.h"
#include "src/io/stereo_pair.h"
#include "src/viz/confidence_figure.h"

DEFINE_string(data_path, "", "Data root of --filenames_file (the world or the KITTI raw root).");
DEFINE_string(filenames_file, "", "monodepth list the runs predicted, '<left> <right>' per line.");
DEFINE_string(frames, "", "Comma-separated indices into the list (default: --num_frames evenly spaced).");
DEFINE_int32(num_frames, 4, "Rows when --frames is not given.");
DEFINE_string(run_a, "", "predict output folder of run A: disparities.npy, confidences.npy, pm_confidences.npy.");
DEFINE_string(run_b, "", "predict output folder of run B: disparities.npy.");
DEFINE_string(label_a, "zncc", "Column title of run A.");
DEFINE_string(label_b, "ssim_l1", "Column title of run B.");
DEFINE_string(out, "", "Output PNG.");
DEFINE_int32(tile_width, 310, "Width of one tile in px; tiles keep the input's aspect.");
DEFINE_double(overlay_alpha, 0.5, "Weight of the confidence colour in the overlay column.");

namespace zdepth {
namespace {

ConfidenceFigureOptions OptionsFromFlags() {
  if (FLAGS_out.empty()) throw InputError("--out is required");
  ConfidenceFigureOptions o;
  o.data_path = FLAGS_data_path;
  o.filenames_file = FLAGS_filenames_file;
  o.run_a = FLAGS_run_a;
  o.run_b = FLAGS_run_b;
  o.label_a = FLAGS_label_a;
  o.label_b = FLAGS_label_b;
  if (!FLAGS_frames.empty()) o.frames = ParseIntegerList(FLAGS_frames, "--frames");
  o.frame_count = FLAGS_num_frames;
  o.tile_width = FLAGS_tile_width;
  o.overlay_alpha = FLAGS_overlay_alpha;
  return o;
}

int Run() {
  const ConfidenceFigureOptions options = OptionsFromFlags();
  const ConfidenceFigure fig = DrawConfidenceFigure(options);
  const std::filesystem::path out(FLAGS_out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  if (!cv::imwrite(FLAGS_out, fig.picture)) throw std::runtime_error("cannot write '" + FLAGS_out + "'");
  std::printf("confidence_figure: %zu rows x %d columns of %dx%d tiles, run A '%s' (%s), run B '%s' (%s)\n",
              fig.rows.size(), kFigureColumns, fig.tile_width, fig.tile_height, options.run_a.c_str(),
              options.label_a.c_str(), options.run_b.c_str(), options.label_b.c_str());
  for (const ConfidenceFigureRow& r : fig.rows)
    std::printf("  frame %d  %s  disparity range 0..%.1f px\n", r.frame, r.left.c_str(), r.max_disparity);
  std::printf("confidence_figure: wrote %s (%dx%d)\n", FLAGS_out.c_str(), fig.picture.cols, fig.picture.rows);
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("Draws the paper's confidence figure for two predict runs (GT, depth A/B, L_PM, confidence, overlay).");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    return zdepth::Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "confidence_figure: error: %s\n", e.what());
  }
  return 1;
}
