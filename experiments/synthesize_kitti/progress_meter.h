#ifndef ZDEPTH_EXPERIMENTS_SYNTHESIZE_KITTI_PROGRESS_METER_H_
#define ZDEPTH_EXPERIMENTS_SYNTHESIZE_KITTI_PROGRESS_METER_H_

// One progress line per ~5 % of the work (and at the end): done / total, elapsed time and
// the ETA extrapolated from the mean time per item so far.

#include <chrono>
#include <string>

namespace zdepth {

class ProgressMeter {
 public:
  explicit ProgressMeter(std::string what);
  void Update(int done, int total);
  double Seconds() const;

 private:
  std::string what_;
  std::chrono::steady_clock::time_point start_;
  int last_percent_ = -1;
};

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_SYNTHESIZE_KITTI_PROGRESS_METER_H_
