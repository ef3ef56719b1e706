#include "experiments/synthesize_kitti/progress_meter.h"

#include <cstdio>
#include <utility>

namespace zdepth {

ProgressMeter::ProgressMeter(std::string what) : what_(std::move(what)), start_(std::chrono::steady_clock::now()) {}

double ProgressMeter::Seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressMeter::Update(int done, int total) {
  const int percent = total > 0 ? 100 * done / total : 100;
  if (percent / 5 == last_percent_ / 5 && done != total) return;
  last_percent_ = percent;
  const double elapsed = Seconds();
  const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
  std::printf("  %3d %% (%d / %d %s)  elapsed %5.0f s  ETA %5.0f s\n", percent, done, total, what_.c_str(),
              elapsed, eta);
  std::fflush(stdout);
}

}  // namespace zdepth
