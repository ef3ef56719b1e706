#ifndef ZDEPTH_SRC_NN_LAYER_PROFILER_H_
#define ZDEPTH_SRC_NN_LAYER_PROFILER_H_

// Wall time per layer and pass, for the benchmark's "where does the time go" table. Off by
// default; when off, Time() just runs the work.

#include <omp.h>
#include <time.h>

#include <string>
#include <vector>

namespace zdepth::nn {

struct LayerTiming {
  std::string name;
  double macs = 0.0;        // forward multiply-accumulates per call (0 for data movement)
  double forward_s = 0.0;   // summed over calls
  double backward_s = 0.0;
  int forward_calls = 0;
  int backward_calls = 0;
};

class LayerProfiler {
 public:
  void Enable(bool on) { enabled_ = on; }
  // Process CPU time instead of wall time: with one thread on a busy machine this counts only
  // the time the layer actually ran (for tuning kernels, not for speed figures).
  void UseCpuClock(bool on) { cpu_clock_ = on; }
  bool enabled() const { return enabled_; }
  const std::vector<LayerTiming>& timings() const { return timings_; }

  template <typename F>
  void Time(const std::string& name, bool backward, double macs, F&& work) {
    if (!enabled_) {
      work();
      return;
    }
    const double t0 = Now();
    work();
    const double dt = Now() - t0;
    LayerTiming& t = Find(name);
    t.macs = macs;
    if (backward) {
      t.backward_s += dt;
      ++t.backward_calls;
    } else {
      t.forward_s += dt;
      ++t.forward_calls;
    }
  }

 private:
  LayerTiming& Find(const std::string& name) {
    for (LayerTiming& t : timings_)
      if (t.name == name) return t;
    timings_.push_back(LayerTiming{name});
    return timings_.back();
  }
  double Now() const {
    if (!cpu_clock_) return omp_get_wtime();
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  }
  bool enabled_ = false;
  bool cpu_clock_ = false;
  std::vector<LayerTiming> timings_;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_LAYER_PROFILER_H_
