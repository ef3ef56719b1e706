#include "src/distributed/scaling_model.h"

#include <algorithm>
#include <stdexcept>

namespace zdepth::dist {

double RingAllreduceBytes(double parameters, int ranks) {
  if (ranks < 1 || parameters < 0) throw std::invalid_argument("RingAllreduceBytes: ranks >= 1, parameters >= 0");
  return 2.0 * (ranks - 1) / ranks * 4.0 * parameters;
}

double AllreduceSeconds(double parameters, int ranks, double gbit_per_s, double latency_s) {
  if (!(gbit_per_s > 0) || latency_s < 0) throw std::invalid_argument("AllreduceSeconds: bandwidth > 0, latency >= 0");
  return 2.0 * (ranks - 1) * latency_s + RingAllreduceBytes(parameters, ranks) / (gbit_per_s / 8.0 * 1e9);
}

double ExposedSeconds(double allreduce_s, double compute_s, double backward_fraction, int buckets, bool overlap) {
  if (!overlap) return allreduce_s;
  if (buckets < 1) throw std::invalid_argument("ExposedSeconds: buckets >= 1");
  return std::max(allreduce_s - backward_fraction * compute_s, allreduce_s / buckets);
}

double Efficiency(double compute_s, double exposed_s) { return compute_s / (compute_s + exposed_s); }

}  // namespace zdepth::dist
