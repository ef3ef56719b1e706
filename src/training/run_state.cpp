#include "src/training/run_state.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "src/io/stereo_pair.h"

namespace zdepth {

namespace {

constexpr const char* kFormat = "zdepth-training-run 1";

std::string ExactDouble(double v) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

}  // namespace

std::string EncodeRunRecord(const RunRecord& r) {
  std::ostringstream s;
  s << "format=" << kFormat << "\n";
  s << "state.step=" << r.state.step << "\n";
  s << "state.epoch=" << r.state.loader.epoch << "\n";
  s << "state.batch=" << r.state.loader.batch << "\n";
  s << "state.skipped_steps=" << r.state.skipped_steps << "\n";
  s << "state.consecutive_skipped=" << r.state.consecutive_skipped << "\n";
  s << "state.best_val_loss=" << ExactDouble(r.state.best_val_loss) << "\n";
  s << "state.best_step=" << r.state.best_step << "\n";
  for (const auto& [key, value] : r.options) s << "option." << key << "=" << value << "\n";
  for (const auto& [key, value] : r.kernels) s << "kernel." << key << "=" << value << "\n";
  return s.str();
}

RunRecord DecodeRunRecord(const std::string& text, const std::string& source) {
  std::map<std::string, std::string> keys;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("checkpoint '" + source + "': metadata line " + std::to_string(number) + " is not key=value");
    keys[line.substr(0, eq)] = line.substr(eq + 1);
  }
  if (keys["format"] != kFormat)
    throw InputError("checkpoint '" + source + "' holds no training-run record (metadata format '" + keys["format"] +
                     "', expected '" + kFormat + "')");
  auto integer = [&](const std::string& key) -> std::int64_t {
    const auto it = keys.find(key);
    if (it == keys.end()) throw InputError("checkpoint '" + source + "': metadata key '" + key + "' is missing");
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(it->second.c_str(), &end, 10);
    if (it->second.empty() || *end != '\0' || errno != 0)
      throw InputError("checkpoint '" + source + "': metadata key '" + key + "' = '" + it->second +
                       "' is not an integer");
    return v;
  };
  RunRecord r;
  r.state.step = integer("state.step");
  r.state.loader.epoch = integer("state.epoch");
  r.state.loader.batch = integer("state.batch");
  r.state.skipped_steps = integer("state.skipped_steps");
  r.state.consecutive_skipped = integer("state.consecutive_skipped");
  r.state.best_step = integer("state.best_step");
  const std::string best = keys["state.best_val_loss"];
  char* end = nullptr;
  r.state.best_val_loss = std::strtod(best.c_str(), &end);
  if (best.empty() || *end != '\0')
    throw InputError("checkpoint '" + source + "': metadata key 'state.best_val_loss' = '" + best +
                     "' is not a number");
  for (const auto& [key, value] : keys) {
    if (key.rfind("option.", 0) == 0) r.options[key.substr(7)] = value;
    if (key.rfind("kernel.", 0) == 0) r.kernels[key.substr(7)] = value;
  }
  return r;
}

std::string CompareRunOptions(const std::map<std::string, std::string>& stored,
                              const std::map<std::string, std::string>& current, const std::string& source) {
  // Options added after checkpoints existed: a checkpoint without them ran their default.
  static const std::map<std::string, std::string> kDefaultWhenAbsent = {{"precision", "fp32"},
                                                                         {"appearance_weights", "none"},
                                                                         {"target_disparity", "none"},
                                                                         {"target_weight", "1"},
                                                                         {"hints", "none"},
                                                                         {"hint_weight", "1"},
                                                                         {"hint_mask", "true"}};
  for (const auto& [key, value] : current) {
    const auto it = stored.find(key);
    const auto fallback = kDefaultWhenAbsent.find(key);
    const std::string was = it != stored.end()              ? it->second
                            : fallback != kDefaultWhenAbsent.end() ? fallback->second
                                                                   : "(none)";
    if (was != value)
      return "checkpoint '" + source + "' was made with --" + key + " " + was + ", this run has --" + key + " " + value;
  }
  return "";
}

}  // namespace zdepth
