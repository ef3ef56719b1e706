#include "src/training/training_options.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "src/kitti/npy.h"

namespace zdepth {

std::string NetworkSizeName(NetworkSize size) {
  switch (size) {
    case NetworkSize::kPaper: return "paper";
    case NetworkSize::kHalf: return "half";
    case NetworkSize::kQuarter: return "quarter";
    case NetworkSize::kTiny: return "tiny";
  }
  return "?";
}

bool ParseNetworkSize(const std::string& name, NetworkSize* size) {
  if (name == "paper") *size = NetworkSize::kPaper;
  else if (name == "half") *size = NetworkSize::kHalf;
  else if (name == "quarter") *size = NetworkSize::kQuarter;
  else if (name == "tiny") *size = NetworkSize::kTiny;
  else return false;
  return true;
}

nn::DepthNetConfig DepthConfigFor(NetworkSize size) {
  return size == NetworkSize::kPaper     ? nn::DepthNetConfig::Paper()
         : size == NetworkSize::kHalf    ? nn::DepthNetConfig::Half()
         : size == NetworkSize::kQuarter ? nn::DepthNetConfig::Quarter()
                                         : nn::DepthNetConfig::Tiny();
}

nn::ConfidenceNetConfig ConfidenceConfigFor(NetworkSize size) {
  return size == NetworkSize::kPaper     ? nn::ConfidenceNetConfig::Paper()
         : size == NetworkSize::kHalf    ? nn::ConfidenceNetConfig::Half()
         : size == NetworkSize::kQuarter ? nn::ConfidenceNetConfig::Quarter()
                                         : nn::ConfidenceNetConfig::Tiny();
}

std::string AppearanceChoiceName(AppearanceChoice choice) {
  switch (choice) {
    case AppearanceChoice::kZncc: return "zncc";
    case AppearanceChoice::kL1: return "l1";
    case AppearanceChoice::kSsimL1: return "ssim_l1";
  }
  return "?";
}

bool ParseAppearanceChoice(const std::string& name, AppearanceChoice* choice) {
  if (name == "zncc") *choice = AppearanceChoice::kZncc;
  else if (name == "l1") *choice = AppearanceChoice::kL1;
  else if (name == "ssim_l1") *choice = AppearanceChoice::kSsimL1;
  else return false;
  return true;
}

std::string ValidateTrainingOptions(const TrainingOptions& o) {
  auto positive = [](std::int64_t v, const char* flag) -> std::string {
    return v >= 1 ? "" : std::string(flag) + " must be >= 1, got " + std::to_string(v);
  };
  if (o.filenames_file.empty()) return "--filenames_file is required";
  if (o.out.empty()) return "--out is required";
  if (o.input_height < 128 || o.input_width < 128 || o.input_height % 128 != 0 || o.input_width % 128 != 0)
    return "--input_width " + std::to_string(o.input_width) + " --input_height " + std::to_string(o.input_height) +
           ": both must be positive multiples of 128 (DepthNet halves the input seven times)";
  for (const std::string& bad : {positive(o.batch_size, "--batch_size"), positive(o.num_epochs, "--num_epochs"),
                                 positive(o.save_every_steps, "--save_every_steps"),
                                 positive(o.log_every_steps, "--log_every_steps"),
                                 positive(o.val_every_steps, "--val_every_steps"), positive(o.threads, "--threads"),
                                 positive(o.max_nonfinite_steps, "--max_nonfinite_steps"),
                                 positive(o.sample_images, "--sample_images")})
    if (!bad.empty()) return bad;
  if (o.max_steps < -1) return "--max_steps must be >= 0 (or -1 for --num_epochs), got " + std::to_string(o.max_steps);
  if (o.keep_every_steps < 0) return "--keep_every_steps must be >= 0, got " + std::to_string(o.keep_every_steps);
  if (o.prefetch_batches < 0) return "--prefetch_batches must be >= 0, got " + std::to_string(o.prefetch_batches);
  if (!(o.learning_rate > 0.0) || !std::isfinite(o.learning_rate))
    return "--learning_rate must be a finite number > 0, got " + std::to_string(o.learning_rate);
  if (!(o.decay_factor > 0.0) || !(o.decay_factor <= 1.0))
    return "--decay_factor must be in (0, 1], got " + std::to_string(o.decay_factor);
  if (o.ranks < 1) return "ranks must be >= 1, got " + std::to_string(o.ranks);
  if (o.bucket_bytes == 0) return "--mpi_bucket_mb must be > 0";
  if (!(o.mpi_timeout_seconds > 0.0) || !std::isfinite(o.mpi_timeout_seconds))
    return "--mpi_timeout_s must be a finite number > 0";
  const std::string bad_loss = ValidateStereoLossOptions(o.loss_options);
  if (!bad_loss.empty()) return bad_loss;
  if (!o.appearance_weights.empty() && o.augment)
    return "--appearance_weights needs --augment=false: a flip would move the weighted pixels";
  if (!o.target_disparity.empty() && o.augment)
    return "--target_disparity needs --augment=false: a flip would move the target";
  if (!(o.target_weight > 0.0) || !std::isfinite(o.target_weight))
    return "--target_weight must be a finite number > 0, got " + std::to_string(o.target_weight);
  if (!(o.hint_weight > 0.0) || !std::isfinite(o.hint_weight))
    return "--hint_weight must be a finite number > 0, got " + std::to_string(o.hint_weight);
  return "";
}

std::vector<float> LoadInputMap(const std::string& flag, const std::string& path, int width, int height) {
  const kitti::NpyFloatStack stack = kitti::ReadNpyFloatStack(path);
  if (stack.count != 1 || stack.width != width || stack.height != height) {
    throw std::invalid_argument(flag + " '" + path + "' is " + std::to_string(stack.count) + " x " +
                                std::to_string(stack.height) + " x " + std::to_string(stack.width) + ", not 1 x " +
                                std::to_string(height) + " x " + std::to_string(width) + " (the input size)");
  }
  for (float v : stack.data)
    if (!(v >= 0.0f) || !std::isfinite(v))
      throw std::invalid_argument(flag + " '" + path + "' holds " + std::to_string(v) +
                                  "; every value must be finite and >= 0");
  return stack.data;
}

std::vector<float> LoadHints(const std::string& path, int pairs, int width, int height) {
  const kitti::NpyFloatStack stack = kitti::ReadNpyFloatStack(path);
  if (stack.count != 2 * pairs || stack.width != width || stack.height != height) {
    throw std::invalid_argument("--hints '" + path + "' is " + std::to_string(stack.count) + " x " +
                                std::to_string(stack.height) + " x " + std::to_string(stack.width) + ", not " +
                                std::to_string(2 * pairs) + " x " + std::to_string(height) + " x " +
                                std::to_string(width) + " (left and right of each of the list's " +
                                std::to_string(pairs) + " pairs at the input size)");
  }
  for (float v : stack.data)
    if (!(v >= 0.0f) || !std::isfinite(v))
      throw std::invalid_argument("--hints '" + path + "' holds " + std::to_string(v) +
                                  "; every value must be finite and >= 0");
  return stack.data;
}

TrainerOptions MakeTrainerOptions(const TrainingOptions& o, std::int64_t total_steps) {
  TrainerOptions t;
  t.depth = DepthConfigFor(o.net);
  t.confidence = ConfidenceConfigFor(o.net);
  t.loss = o.loss_options;
  t.loss.appearance = o.loss == AppearanceChoice::kSsimL1 ? AppearanceLoss::kSsimL1 : AppearanceLoss::kZnccL1;
  t.learning_rate = o.learning_rate;
  t.schedule = o.lr_schedule;
  t.total_steps = std::max<std::int64_t>(total_steps, 1);
  t.decay_factor = o.decay_factor;
  t.seed = o.seed;
  t.train_confidence = o.train_confidence;
  if (!o.appearance_weights.empty())
    t.left_weight = LoadInputMap("--appearance_weights", o.appearance_weights, o.input_width, o.input_height);
  if (!o.target_disparity.empty())
    t.left_target = LoadInputMap("--target_disparity", o.target_disparity, o.input_width, o.input_height);
  t.target_weight = o.target_weight;
  t.hint_weight = o.hint_weight;
  t.hint_mask = o.hint_mask;
  return t;
}

std::map<std::string, std::string> RunDefiningOptions(const TrainingOptions& o, int list_pairs) {
  auto number = [](double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
  };
  const StereoLossOptions& l = o.loss_options;
  std::string patches;
  for (std::size_t i = 0; i < l.patch_sizes.size(); ++i) patches += (i ? "," : "") + std::to_string(l.patch_sizes[i]);
  return {{"net", NetworkSizeName(o.net)},
          {"input_width", std::to_string(o.input_width)},
          {"input_height", std::to_string(o.input_height)},
          {"batch_size", std::to_string(o.batch_size * o.ranks)},
          {"num_epochs", std::to_string(o.num_epochs)},
          {"max_steps", std::to_string(o.max_steps)},
          {"learning_rate", number(o.learning_rate)},
          {"lr_schedule", nn::ScheduleKindName(o.lr_schedule)},
          {"decay_factor", number(o.decay_factor)},
          {"loss", AppearanceChoiceName(o.loss)},
          {"w_p", number(l.weights.pm)},
          {"w_v", number(l.weights.vr)},
          {"w_d", number(l.weights.ds)},
          {"w_c", number(l.weights.dc)},
          {"patch_sizes", patches},
          {"train_confidence", o.train_confidence ? "true" : "false"},
          {"precision", nn::ConvPrecisionName(o.precision)},
          {"seed", std::to_string(o.seed)},
          {"augment", o.augment ? "true" : "false"},
          {"filenames_file", o.filenames_file},
          {"appearance_weights", o.appearance_weights.empty() ? "none" : o.appearance_weights},
          {"target_disparity", o.target_disparity.empty() ? "none" : o.target_disparity},
          {"target_weight", number(o.target_weight)},
          {"hints", o.hints.empty() ? "none" : o.hints},
          {"hint_weight", number(o.hint_weight)},
          {"hint_mask", o.hint_mask ? "true" : "false"},
          {"train_pairs", std::to_string(list_pairs)}};
}

}  // namespace zdepth
