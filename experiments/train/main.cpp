// Trains DepthNet and ConfidenceNet on the stereo pairs of a monodepth-style file list
// (issue 11): data loading with Godard et al.'s augmentation and a prefetch thread, the
// paper's or monodepth's learning-rate schedule, progress, log.csv, pictures, checkpoints
// with the whole run state, --resume, SIGINT/SIGTERM handling and validation.
//
//   build/experiments/train --data_path D --filenames_file D/splits/train_files.txt --out runs/x
//   build/experiments/train ... --out runs/x --resume          # continue from runs/x/checkpoints/latest.ckpt
//   mpirun -np N build/experiments/train ... --batch_size B    # data-parallel, global batch N x B (issue 14)
//
// flags -> options -> validate -> RunTraining (src/training/training_run.h) -> report.

#include <csignal>
#include <cstdio>
#include <string>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "src/distributed/communicator.h"
#include "src/io/integer_list.h"
#include "src/io/stereo_pair.h"
#include "src/training/training_run.h"

DEFINE_string(data_path, "", "Data root; the file lists' paths are relative to it.");
DEFINE_string(filenames_file, "", "Training pairs, monodepth's format: '<left> <right>' per line.");
DEFINE_string(val_filenames_file, "", "Validation pairs (same format); empty: no validation, no best.ckpt.");
DEFINE_int32(input_height, 256, "Network input height (monodepth's 256); a multiple of 128.");
DEFINE_int32(input_width, 512, "Network input width (monodepth's 512); a multiple of 128.");
DEFINE_int32(batch_size, 4, "Pairs per step and rank (the paper's 4); under mpirun -np N the global batch is N x this.");
DEFINE_int32(num_epochs, 50, "Epochs (the paper's 50), unless --max_steps >= 0.");
DEFINE_int64(max_steps, -1, "Steps to train, overriding --num_epochs when >= 0; 0 saves the initial weights "
                            "(the untrained baseline).");
DEFINE_double(learning_rate, 1e-4, "Initial learning rate (the paper's 1e-4).");
DEFINE_string(lr_schedule, "paper", "'paper': x --decay_factor after half of the steps; 'monodepth': x0.5 at 3/5 "
                                    "and x0.25 at 4/5 of the steps.");
DEFINE_double(decay_factor, 0.5, "Decay of the 'paper' schedule; the paper gives none, 0.5 is an assumption.");
DEFINE_string(loss, "zncc", "'zncc': Eq. 2; 'l1': Eq. 2 with w_p = 0; 'ssim_l1': Godard et al.'s appearance term.");
DEFINE_double(w_p, 0.5, "w_p of Eq. 2 (patch matching, ZNCC); the paper's 0.5. Must be 0 or default with --loss l1.");
DEFINE_double(w_v, 1.0, "w_v of Eq. 2 (view reconstruction, L1); the paper's 1.");
DEFINE_double(w_d, 0.1, "w_d of Eq. 2 (edge-aware disparity smoothness); the paper's 0.1.");
DEFINE_double(w_c, 1.0, "w_c of Eq. 2 (left-right consistency); the paper's 1.");
DEFINE_string(patch_sizes, "5,5,7,9", "ZNCC patch size per scale, full to 1/8 (the paper's 5,5,7,9); 4 odd numbers.");
DEFINE_string(net, "paper", "'paper' (published channel counts), 'half' (all halved, ~1/4 of the MACs), 'quarter' (~1/16) or 'tiny'.");
DEFINE_bool(train_confidence, true, "Train ConfidenceNet alongside DepthNet (Eq. 9).");
DEFINE_string(precision, "fp32", "Convolution operands: 'fp32', or 'bf16' (bfloat16 operands with float sums, the "
              "operands of PyTorch's CPU autocast; weights, losses and Adam stay float; fast on CPUs with AVX512_BF16).");
DEFINE_uint64(seed, 1, "Seed of the initial weights, the epoch shuffles and the augmentation draws.");
DEFINE_string(out, "", "Run folder: checkpoints/, log.csv, val.csv, curves.png, samples.png.");
DEFINE_bool(resume, false, "Continue the run in --out from checkpoints/latest.ckpt (same options required).");
DEFINE_int64(save_every_steps, 1000, "Checkpoint (and pictures) interval in steps; also saved at the end.");
DEFINE_int64(keep_every_steps, 0, "0: none; N: also keep checkpoints/step_<s>.ckpt at every step s divisible by N "
             "(a run evaluated at several budgets); not part of the run record.");
DEFINE_int64(log_every_steps, 50, "Progress line and log.csv row interval in steps (step 1 is always logged).");
DEFINE_int64(val_every_steps, 500, "Validation interval in steps (with --val_filenames_file).");
DEFINE_int32(threads, 2, "OpenMP threads of the training step.");
DEFINE_int32(prefetch_batches, 2, "Batches decoded ahead on a background thread; 0 loads on the training thread.");
DEFINE_string(appearance_weights, "",
              "Not the paper's: a .npy of one input_height x input_width map, the weight >= 0 of each pixel's "
              "full-scale left L_PM and L_VR (issue 25's diagnostic of the thin structures; needs --augment=false).");
DEFINE_string(target_disparity, "",
              "Not the paper's: a .npy of one input_height x input_width map of width fractions (0 = unknown); "
              "--target_weight x the L1 pull of the full-scale left disparity towards it joins L_total (issue 25's "
              "capacity control; needs --augment=false).");
DEFINE_double(target_weight, 1.0, "Weight of the --target_disparity term.");
DEFINE_string(hints, "",
              "Not the paper's: Depth Hints (Watson et al. 2019). A .npy of 2 maps per training pair at the input "
              "size (left, right; width fractions, 0 = none), as depth_hints writes them; where a hint explains the "
              "views better than the net's disparity, --hint_weight x the L1 pull towards it joins L_total "
              "(src/losses/hint_loss.h). Follows the flips: works with --augment.");
DEFINE_double(hint_weight, 1.0, "w_H of the --hints term.");
DEFINE_bool(hint_mask, true, "false: the --hints supervise every pixel they give, not only where they explain the views "
                             "better than the net (not Depth Hints: a supervised control, e.g. GT hints with "
                             "--w_p 0 --w_v 0 --w_d 0 --w_c 0).");
DEFINE_bool(augment, true, "Godard et al.'s augmentation (flip-swap, gamma, brightness, colour; p = 0.5 each).");
DEFINE_int32(max_nonfinite_steps, 10, "This many non-finite (skipped) steps in a row stop the run with an error.");
DEFINE_double(mpi_bucket_mb, 4.0, "Under mpirun: gradient bucket size in MB; each bucket's MPI_Iallreduce starts "
                                  "as soon as the backward has finished its layers.");
DEFINE_double(mpi_timeout_s, 600.0, "Under mpirun: a collective waiting longer than this ends the job (a rank died).");
DEFINE_int32(sample_images, 4, "Images (rows) of samples.png: the first of the validation list, else of the training list.");

namespace zdepth {
namespace {

volatile std::sig_atomic_t g_stop = 0;

void OnSignal(int signal) {
  g_stop = signal;
  std::signal(signal, SIG_DFL);  // a second signal ends the process at once
}

std::array<int, kPyramidLevels> ParsePatchSizes(const std::string& text) {
  const std::vector<int> sizes = ParseIntegerList(text, "--patch_sizes");
  if (sizes.size() != kPyramidLevels)
    throw InputError("--patch_sizes '" + text + "': need " + std::to_string(kPyramidLevels) + " sizes, got " +
                     std::to_string(sizes.size()));
  std::array<int, kPyramidLevels> out{};
  std::copy(sizes.begin(), sizes.end(), out.begin());
  return out;
}

TrainingOptions OptionsFromFlags() {
  TrainingOptions o;
  o.data_path = FLAGS_data_path;
  o.filenames_file = FLAGS_filenames_file;
  o.val_filenames_file = FLAGS_val_filenames_file;
  o.input_height = FLAGS_input_height;
  o.input_width = FLAGS_input_width;
  o.batch_size = FLAGS_batch_size;
  o.num_epochs = FLAGS_num_epochs;
  o.max_steps = FLAGS_max_steps;
  o.learning_rate = FLAGS_learning_rate;
  if (!nn::ParseScheduleKind(FLAGS_lr_schedule, &o.lr_schedule))
    throw InputError("--lr_schedule must be 'paper' or 'monodepth', not '" + FLAGS_lr_schedule + "'");
  o.decay_factor = FLAGS_decay_factor;
  if (!ParseAppearanceChoice(FLAGS_loss, &o.loss))
    throw InputError("--loss must be 'zncc', 'l1' or 'ssim_l1', not '" + FLAGS_loss + "'");
  o.loss_options.weights.pm = FLAGS_w_p;
  o.loss_options.weights.vr = FLAGS_w_v;
  o.loss_options.weights.ds = FLAGS_w_d;
  o.loss_options.weights.dc = FLAGS_w_c;
  o.loss_options.patch_sizes = ParsePatchSizes(FLAGS_patch_sizes);
  if (o.loss == AppearanceChoice::kL1) {
    if (!gflags::GetCommandLineFlagInfoOrDie("w_p").is_default && FLAGS_w_p != 0.0)
      throw InputError("--loss l1 is Eq. 2 with w_p = 0; --w_p " + std::to_string(FLAGS_w_p) + " contradicts it");
    o.loss_options.weights.pm = 0.0;
  }
  if (o.loss == AppearanceChoice::kSsimL1)
    for (const char* flag : {"w_p", "w_v"})
      if (!gflags::GetCommandLineFlagInfoOrDie(flag).is_default)
        throw InputError(std::string("--loss ssim_l1 replaces w_p L_PM + w_v L_VR by 0.85 L_SSIM + 0.15 L_VR; --") +
                         flag + " does not apply");
  if (!ParseNetworkSize(FLAGS_net, &o.net))
    throw InputError("--net must be 'paper', 'half', 'quarter' or 'tiny', not '" + FLAGS_net + "'");
  o.train_confidence = FLAGS_train_confidence;
  if (!nn::ParseConvPrecision(FLAGS_precision, &o.precision))
    throw InputError("--precision must be 'fp32' or 'bf16', not '" + FLAGS_precision + "'");
  o.seed = FLAGS_seed;
  o.out = FLAGS_out;
  o.resume = FLAGS_resume;
  o.save_every_steps = FLAGS_save_every_steps;
  o.keep_every_steps = FLAGS_keep_every_steps;
  o.log_every_steps = FLAGS_log_every_steps;
  o.val_every_steps = FLAGS_val_every_steps;
  o.threads = FLAGS_threads;
  o.prefetch_batches = FLAGS_prefetch_batches;
  o.augment = FLAGS_augment;
  o.appearance_weights = FLAGS_appearance_weights;
  o.target_disparity = FLAGS_target_disparity;
  o.target_weight = FLAGS_target_weight;
  o.hints = FLAGS_hints;
  o.hint_weight = FLAGS_hint_weight;
  o.hint_mask = FLAGS_hint_mask;
  o.max_nonfinite_steps = FLAGS_max_nonfinite_steps;
  o.sample_images = FLAGS_sample_images;
  o.ranks = zdepth::dist::Communicator::World().size();
  if (!(FLAGS_mpi_bucket_mb > 0.0) || !(FLAGS_mpi_bucket_mb < 2048.0))
    throw InputError("--mpi_bucket_mb must be in (0, 2048), got " + std::to_string(FLAGS_mpi_bucket_mb));
  o.bucket_bytes = static_cast<std::size_t>(FLAGS_mpi_bucket_mb * 1048576.0);
  o.mpi_timeout_seconds = FLAGS_mpi_timeout_s;
  return o;
}

int Run(int argc) {
  if (argc > 1) throw InputError("unexpected argument (every input is a flag; see --help)");
  const TrainingOptions options = OptionsFromFlags();
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const TrainingRunResult r = RunTraining(options, &g_stop, stdout);
  return r.interrupted ? 0 : 0;
}

}  // namespace
}  // namespace zdepth

int main(int argc, char** argv) {
  gflags::SetUsageMessage("Trains DepthNet + ConfidenceNet on a stereo file list (see docs/training.md).");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  try {
    return zdepth::Run(argc);
  } catch (const std::exception& e) {
    const zdepth::dist::Communicator& comm = zdepth::dist::Communicator::World();
    if (comm.distributed())
      std::fprintf(stderr, "train: rank %d of %d: error: %s\n", comm.rank(), comm.size(), e.what());
    else
      std::fprintf(stderr, "train: error: %s\n", e.what());
  }
  return 1;
}
