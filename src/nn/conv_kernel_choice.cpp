#include "src/nn/conv_kernel_choice.h"

#include <fcntl.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace zdepth::nn {

namespace {

constexpr const char* kPassNames[] = {"forward", "dW", "dL/din", "upsampled"};
constexpr const char* kKernelNames[] = {"blocked", "gemm",      "rows_direct", "rows_im2col", "fused",
                                        "unfused", "blocked16", "fused16",     "winograd",    "winograd16"};

// ZDEPTH_CONV_KERNELS, read once.
KernelPolicy EnvironmentPolicy() {
  static const KernelPolicy policy = [] {
    const char* env = std::getenv("ZDEPTH_CONV_KERNELS");
    if (env == nullptr || *env == '\0' || std::strcmp(env, "measured") == 0) return KernelPolicy::kMeasured;
    if (std::strcmp(env, "rules") == 0) return KernelPolicy::kRules;
    throw std::invalid_argument(std::string("ZDEPTH_CONV_KERNELS must be 'measured' or 'rules', got '") + env + "'");
  }();
  return policy;
}

std::atomic<int> g_forced[4] = {-1, -1, -1, -1};  // per ConvPass: a ConvKernel, or -1
std::atomic<int> g_policy{-1};                     // SetKernelPolicy's KernelPolicy, or -1

// How many of this thread's Choose calls are measuring (a timer's passes ask for their own
// choices on the same thread): > 0 inside a measurement.
thread_local int t_measuring = 0;
struct MeasuringScope {
  MeasuringScope() { ++t_measuring; }
  ~MeasuringScope() { --t_measuring; }
  MeasuringScope(const MeasuringScope&) = delete;
  MeasuringScope& operator=(const MeasuringScope&) = delete;
};

// The cache file, or "" for none.
std::string CachePath() {
  if (const char* env = std::getenv("ZDEPTH_KERNEL_CACHE"); env != nullptr && *env != '\0')
    return std::strcmp(env, "none") == 0 ? "" : env;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return std::string(xdg) + "/zdepth/conv_kernels.tsv";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::string(home) + "/.cache/zdepth/conv_kernels.tsv";
  return "";
}

// "model name" (family F, model M) from /proc/cpuinfo; VMs often report a generic name.
std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, name = "unknown CPU", family = "?", model = "?";
  bool have_name = false, have_family = false, have_model = false;
  auto value = [](const std::string& l) {
    const std::size_t colon = l.find(':');
    std::string v = colon == std::string::npos ? "" : l.substr(colon + 1);
    v.erase(0, v.find_first_not_of(" \t"));
    return v;
  };
  while (std::getline(in, line) && !(have_name && have_family && have_model)) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string field = line.substr(0, colon);
    field.erase(field.find_last_not_of(" \t") + 1);
    if (!have_name && field == "model name") {
      name = value(line);
      have_name = true;
    } else if (!have_family && field == "cpu family") {
      family = value(line);
      have_family = true;
    } else if (!have_model && field == "model") {
      model = value(line);
      have_model = true;
    }
  }
  return name + " (family " + family + ", model " + model + ")";
}

const char* BuildIsa() {
#if defined(__AVX512F__)
  return "avx512";
#elif defined(__AVX2__) && defined(__FMA__)
  return "avx2";
#else
  return "portable";
#endif
}

// Tabs and newlines would break the file's lines; keys never hold them, but be sure.
bool Printable(const std::string& text) { return text.find_first_of("\t\n\r") == std::string::npos; }

// One whole line with one write(2) on an O_APPEND descriptor: concurrent processes' lines do
// not interleave on a local file system. Failures only cost a later re-measurement.
void AppendLine(const std::string& path, const std::string& line) {
  std::error_code error;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), error);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return;
  const ssize_t written = ::write(fd, line.data(), line.size());
  (void)written;
  ::close(fd);
}

}  // namespace

const char* ConvPassName(ConvPass pass) { return kPassNames[static_cast<int>(pass)]; }
const char* ConvKernelName(ConvKernel kernel) { return kKernelNames[static_cast<int>(kernel)]; }

bool ParseConvPass(const std::string& name, ConvPass* pass) {
  for (int i = 0; i < static_cast<int>(std::size(kPassNames)); ++i)
    if (name == kPassNames[i]) {
      *pass = static_cast<ConvPass>(i);
      return true;
    }
  return false;
}

bool ParseConvKernel(const std::string& name, ConvKernel* kernel) {
  for (int i = 0; i < static_cast<int>(std::size(kKernelNames)); ++i)
    if (name == kKernelNames[i]) {
      *kernel = static_cast<ConvKernel>(i);
      return true;
    }
  return false;
}

// The activation is not part of the key: it runs in the same epilogue (forward) or before
// the pass (backward) whatever the kernel.
std::string KernelKey(const Conv2dShape& s, ConvPass pass) { return std::string(ConvPassName(pass)) + " " + s.ToString(); }

KernelPolicy ActiveKernelPolicy() {
  const int set = g_policy.load(std::memory_order_relaxed);
  if (set >= 0) return static_cast<KernelPolicy>(set);
  return ConvLayoutIsExplicit() ? KernelPolicy::kRules : EnvironmentPolicy();
}

void SetKernelPolicy(std::optional<KernelPolicy> policy) {
  g_policy.store(policy ? static_cast<int>(*policy) : -1, std::memory_order_relaxed);
}

std::string KernelMachineKey(int threads) {
  static const std::string cpu = CpuModel();
  return cpu + " | " + BuildIsa() + " | " + std::to_string(threads) + " threads | kernels v" +
         std::to_string(kKernelSetVersion);
}

void ForceConvKernel(ConvPass pass, std::optional<ConvKernel> kernel) {
  g_forced[static_cast<int>(pass)].store(kernel ? static_cast<int>(*kernel) : -1, std::memory_order_relaxed);
}

std::optional<ConvKernel> ForcedConvKernel(ConvPass pass) {
  const int k = g_forced[static_cast<int>(pass)].load(std::memory_order_relaxed);
  if (k < 0) return std::nullopt;
  return static_cast<ConvKernel>(k);
}

KernelChoices& KernelChoices::Global() {
  static KernelChoices choices;
  return choices;
}

void KernelChoices::LoadCacheLocked() {
  if (cache_loaded_) return;
  cache_loaded_ = true;
  const std::string path = CachePath();
  if (path.empty()) return;
  std::ifstream in(path);
  std::string line;
  int number = 0, skipped = 0;
  while (std::getline(in, line)) {
    ++number;
    // machine \t pass \t shape \t kernel \t seconds
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t tab; (tab = line.find('\t', start)) != std::string::npos; start = tab + 1)
      fields.push_back(line.substr(start, tab - start));
    fields.push_back(line.substr(start));
    ConvPass pass;
    ConvKernel kernel;
    if (fields.size() != 5 || !ParseConvPass(fields[1], &pass) || !ParseConvKernel(fields[3], &kernel)) {
      ++skipped;
      continue;
    }
    // The first line of a key wins: every reader of one file then agrees.
    cache_.emplace(fields[0] + '\t' + fields[1] + " " + fields[2], kernel);
  }
  if (skipped > 0)
    std::fprintf(stderr, "conv kernels: %d of %d lines of '%s' are not choices; skipped\n", skipped, number,
                 path.c_str());
}

ConvKernel KernelChoices::Choose(const Conv2dShape& s, ConvPass pass, const std::vector<ConvKernel>& candidates,
                                 ConvKernel rule, const PassTimer& timer) {
  if (candidates.empty()) throw std::logic_error("KernelChoices::Choose: no candidate for " + s.ToString());
  const std::string key = KernelKey(s, pass);
  const auto applies = [&](ConvKernel k) { return std::find(candidates.begin(), candidates.end(), k) != candidates.end(); };
  const bool nested = t_measuring > 0;  // asked by a timer: remembered, not recorded
  std::unique_lock<std::mutex> lock(mutex_);
  const auto remember = [&](ConvKernel k) {
    chosen_[key] = k;
    if (!nested) recorded_[key] = k;
    return k;
  };
  if (const std::optional<ConvKernel> forced = ForcedConvKernel(pass); forced && applies(*forced)) return remember(*forced);
  if (const auto it = pinned_.find(key); it != pinned_.end() && applies(it->second)) return remember(it->second);
  if (ActiveKernelPolicy() == KernelPolicy::kRules) return remember(rule);
  if (const auto it = chosen_.find(key); it != chosen_.end()) return remember(it->second);
  if (candidates.size() == 1) return remember(candidates.front());
  const std::string machine = KernelMachineKey(omp_get_max_threads());
  LoadCacheLocked();
  if (const auto it = cache_.find(machine + '\t' + key); it != cache_.end() && applies(it->second))
    return remember(it->second);
  // Measured without the lock: the timer may run passes that ask for their own choices.
  lock.unlock();
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> seconds;
  {
    const MeasuringScope measuring;
    for (ConvKernel k : candidates) seconds.push_back(timer(s, pass, k));
  }
  const std::size_t best = std::min_element(seconds.begin(), seconds.end()) - seconds.begin();
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  lock.lock();
  if (!nested) tuning_seconds_ += spent;  // a nested measurement's time is in the outer one's
  ++measured_keys_;
  const auto [it, inserted] = chosen_.emplace(key, candidates[best]);
  if (inserted) {
    std::ostringstream line;
    line << machine << '\t' << ConvPassName(pass) << '\t' << s.ToString() << '\t' << ConvKernelName(candidates[best])
         << '\t';
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      char figure[32];
      std::snprintf(figure, sizeof figure, "%.3g", seconds[i]);
      line << (i ? "," : "") << ConvKernelName(candidates[i]) << ':' << figure;
    }
    line << '\n';
    const std::string path = CachePath();
    if (!path.empty() && Printable(machine)) AppendLine(path, line.str());
    cache_.emplace(machine + '\t' + key, candidates[best]);
  }
  if (!nested) recorded_[key] = it->second;
  return it->second;
}

std::map<std::string, std::string> KernelChoices::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::string> out;
  for (const auto& [key, kernel] : pinned_) out[key] = ConvKernelName(kernel);
  for (const auto& [key, kernel] : recorded_) out[key] = ConvKernelName(kernel);  // what ran wins
  return out;
}

void KernelChoices::Install(const std::map<std::string, std::string>& choices) {
  std::map<std::string, ConvKernel> parsed;
  for (const auto& [key, name] : choices) {
    ConvKernel kernel;
    if (!ParseConvKernel(name, &kernel))
      throw std::invalid_argument("convolution kernel '" + name + "' (for " + key + ") is not one this build knows");
    parsed[key] = kernel;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [key, kernel] : parsed) pinned_[key] = kernel;
}

void KernelChoices::Clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  chosen_.clear();
  recorded_.clear();
  pinned_.clear();
  cache_.clear();
  cache_loaded_ = false;
  tuning_seconds_ = 0.0;
  measured_keys_ = 0;
}

double KernelChoices::tuning_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tuning_seconds_;
}

int KernelChoices::measured_keys() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return measured_keys_;
}

}  // namespace zdepth::nn
