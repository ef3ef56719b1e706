// The analytic gradient of one whole training step, written out for an independent autodiff
// to check (issue 27: the PyTorch twin, python/zdepth/, computes the same step with
// autograd). For one batch of a file list, without augmentation, at the weights of
// --checkpoint (or the Glorot initialisation of --seed):
//   DepthNet forward, Eq. 2 at 4 scales and both views (or its SSIM + L1 variant),
//   ConfidenceNet forward, Eq. 9, both backwards: Trainer::Step, whose gradient buffers
//   still hold dL/dparameters at the step's weights after its Adam update.
//
//   step_gradients --net tiny --loss zncc --data_path W --filenames_file W/splits/train_files.txt
//                  --input_width 256 --input_height 128 --batch_size 2 --out DIR
//   -> DIR/weights.ckpt                the weights of the step (a checkpoint, src/nn/checkpoint.h)
//      DIR/left.npy, right.npy         the batch as the networks saw it: (N * 3, H, W) float32
//      DIR/disparity_<s>.npy           DepthNet's outputs, (N * 2, H >> s, W >> s), s = 0..3
//      DIR/confidence.npy, lpm.npy     ConfidenceNet's output and the L_PM target, (N, H, W)
//      DIR/depth_gradients.npy         dL_total/d DepthNet's parameters, (1, 1, P) in the
//      DIR/confidence_gradients.npy    checkpoint's flat order; dL_conf/d ConfidenceNet's
//      DIR/summary.json                the loss terms, the options, the shapes
//
// flags -> validate -> build the trainer and the batch -> step -> write.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "src/data/stereo_dataset.h"
#include "src/io/json_writer.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"
#include "src/losses/paper_loss.h"
#include "src/trainer/stereo_batch.h"
#include "src/trainer/trainer.h"
#include "src/training/training_options.h"

DEFINE_string(checkpoint, "", "Weights of the step (a train checkpoint); empty: the Glorot initialisation of --seed.");
DEFINE_string(net, "tiny", "Network size: paper, half, quarter or tiny (must match --checkpoint).");
DEFINE_string(loss, "zncc", "zncc (Eq. 2), l1 (w_p = 0) or ssim_l1 (Godard et al.'s appearance term).");
DEFINE_uint64(seed, 1, "Seed of the initial weights without --checkpoint (train's --seed).");
DEFINE_string(data_path, "", "Data root of the file list.");
DEFINE_string(filenames_file, "", "monodepth file list; its first --batch_size pairs are the batch.");
DEFINE_int32(input_width, 256, "Network input width (a multiple of 128).");
DEFINE_int32(input_height, 128, "Network input height (a multiple of 128).");
DEFINE_int32(batch_size, 2, "Pairs in the batch.");
DEFINE_string(flipped_backward, "none",
              "Negative control: pm, vr, ds, dc or ssim runs its backward with the sign flipped, a wrong "
              "derivative that the comparison must catch; none for the real step.");
DEFINE_string(out, "", "Output folder (created).");

namespace zdepth {
namespace {

void ValidateFlags(int argc, char** argv) {
  if (argc > 1) throw InputError(std::string("unexpected argument '") + argv[1] + "' (flags start with --)");
  if (FLAGS_data_path.empty() || FLAGS_filenames_file.empty() || FLAGS_out.empty())
    throw InputError("give --data_path, --filenames_file and --out");
  if (FLAGS_batch_size < 1) throw InputError("--batch_size must be >= 1");
  if (FLAGS_input_width % 128 != 0 || FLAGS_input_height % 128 != 0 || FLAGS_input_width < 128 ||
      FLAGS_input_height < 128)
    throw InputError("--input_width and --input_height must be positive multiples of 128");
}

TrainerOptions MakeOptions() {
  TrainingOptions o;
  if (!ParseNetworkSize(FLAGS_net, &o.net)) throw InputError("--net must be paper, half, quarter or tiny");
  if (!ParseAppearanceChoice(FLAGS_loss, &o.loss)) throw InputError("--loss must be zncc, l1 or ssim_l1");
  if (o.loss == AppearanceChoice::kL1) o.loss_options.weights.pm = 0.0;
  o.seed = FLAGS_seed;
  LossTerm flipped = LossTerm::kNone;
  if (!ParseLossTerm(FLAGS_flipped_backward, &flipped))
    throw InputError("--flipped_backward must be none, pm, vr, ds, dc or ssim");
  o.loss_options.flipped_backward = flipped;
  return MakeTrainerOptions(o, 1);
}

// (N * C, H, W) of an NCHW float buffer.
void WriteStack(const std::string& path, const float* data, int planes, int height, int width) {
  kitti::NpyFloatStack s;
  s.count = planes;
  s.height = height;
  s.width = width;
  s.data.assign(data, data + static_cast<std::size_t>(planes) * height * width);
  kitti::WriteNpyFloatStack(path, s);
}

void WriteFlat(const std::string& path, const float* data, std::size_t count) {
  WriteStack(path, data, 1, 1, static_cast<int>(count));
}

// The loss terms at full precision (null if not finite), the options and the sizes; the
// PyTorch twin (python/tests/test_twin.py) reads batch, input_height and input_width.
void WriteSummary(const std::string& path, const StepReport& r, Trainer& t, int n) {
  const LossTerms& d = r.depth;
  nlohmann::ordered_json summary = nlohmann::ordered_json::object();
  summary["net"] = FLAGS_net;
  summary["loss"] = FLAGS_loss;
  summary["flipped_backward"] = FLAGS_flipped_backward;
  summary["batch"] = n;
  summary["input_width"] = FLAGS_input_width;
  summary["input_height"] = FLAGS_input_height;
  summary["checkpoint"] = FLAGS_checkpoint;
  summary["seed"] = FLAGS_seed;
  nlohmann::ordered_json terms = nlohmann::ordered_json::object();
  terms["pm"] = d.pm;
  terms["vr"] = d.vr;
  terms["ds"] = d.ds;
  terms["dc"] = d.dc;
  terms["ssim"] = d.ssim;
  terms["total"] = d.total;
  terms["confidence"] = r.confidence;
  summary["terms"] = terms;
  summary["depth_parameters"] = t.depth_net().parameter_count();
  summary["confidence_parameters"] = t.confidence_net().parameter_count();
  summary["depth_net"] = t.options().depth.Describe();
  summary["confidence_net"] = t.options().confidence.Describe();
  WriteJsonFile(path, summary);
}

int Run(int argc, char** argv) {
  ValidateFlags(argc, argv);
  Trainer trainer(MakeOptions());
  if (!FLAGS_checkpoint.empty()) trainer.Load(FLAGS_checkpoint);
  const StereoDataset list = StereoDataset::Open(FLAGS_data_path, FLAGS_filenames_file);
  if (list.size() < FLAGS_batch_size)
    throw InputError("'" + FLAGS_filenames_file + "' has " + std::to_string(list.size()) + " pairs, fewer than --batch_size");
  std::vector<StereoSample> samples;
  for (int i = 0; i < FLAGS_batch_size; ++i) samples.push_back(list.Load(i, FLAGS_input_width, FLAGS_input_height));
  std::vector<const Image*> lefts, rights;
  for (const StereoSample& s : samples) {
    lefts.push_back(&s.left);
    rights.push_back(&s.right);
  }
  StereoBatch batch;
  batch.Set(lefts, rights);

  std::filesystem::create_directories(FLAGS_out);
  trainer.Save(FLAGS_out + "/weights.ckpt");  // before the step's update
  const StepReport report = trainer.Step(batch);
  if (report.skipped) throw InputError("the step was skipped: " + report.skip_reason);

  const int n = FLAGS_batch_size, h = FLAGS_input_height, w = FLAGS_input_width;
  std::vector<float> right(static_cast<std::size_t>(n) * 3 * h * w);
  for (int b = 0; b < n; ++b) std::copy(rights[b]->data.begin(), rights[b]->data.end(), right.begin() + b * rights[b]->data.size());
  WriteStack(FLAGS_out + "/left.npy", batch.left.data(), n * 3, h, w);
  WriteStack(FLAGS_out + "/right.npy", right.data(), n * 3, h, w);
  for (int s = 0; s < nn::kDisparityScales; ++s)
    WriteStack(FLAGS_out + "/disparity_" + std::to_string(s) + ".npy", trainer.depth_net().disparity(s).data(), n * 2,
               h >> s, w >> s);
  WriteStack(FLAGS_out + "/confidence.npy", trainer.confidence_net().confidence().data(), n, h, w);
  WriteStack(FLAGS_out + "/lpm.npy", trainer.lpm_left().data(), n, h, w);
  WriteFlat(FLAGS_out + "/depth_gradients.npy", trainer.depth_net().parameters().gradients(),
            trainer.depth_net().parameter_count());
  WriteFlat(FLAGS_out + "/confidence_gradients.npy", trainer.confidence_net().parameters().gradients(),
            trainer.confidence_net().parameter_count());
  WriteSummary(FLAGS_out + "/summary.json", report, trainer, n);
  std::printf("step_gradients: %s net, loss %s, batch %d at %dx%d: L_total %.9g, L_conf %.9g; wrote %s\n",
              FLAGS_net.c_str(), FLAGS_loss.c_str(), n, w, h, report.depth.total, report.confidence,
              FLAGS_out.c_str());
  return 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("the analytic gradient of one training step, for an independent autodiff (see the header)");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    return zdepth::Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_gradients: error: %s\n", e.what());
    return 1;
  }
}
