#ifndef ZDEPTH_SRC_DISTRIBUTED_SCALING_MODEL_H_
#define ZDEPTH_SRC_DISTRIBUTED_SCALING_MODEL_H_

// A first-order model of synchronous data-parallel training on N nodes (issue 14):
//   ring allreduce of P float32 gradients: each rank sends (and receives)
//     bytes(N) = 2 (N - 1) / N x 4 P                      [reduce-scatter + all-gather]
//   in 2 (N - 1) messages, so on a link of b Gb/s with a per-message latency a
//     t_allreduce(N) = 2 (N - 1) a + bytes(N) / (b / 8 x 1e9)
//   a step of compute time t_c, of which the backward is the fraction f: with the gradient
//   buckets started during the backward, up to the backward after the first bucket can hide
//   communication; the last bucket (1 / buckets of the bytes) is always exposed:
//     exposed = max(t_allreduce - f t_c, t_allreduce / buckets)   (overlap)
//     exposed = t_allreduce                                         (no overlap)
//   efficiency(N) = t_c / (t_c + exposed): the speed-up over one node is N x efficiency
//   (the global batch grows with N; each node keeps its batch).

#include <cstddef>

namespace zdepth::dist {

double RingAllreduceBytes(double parameters, int ranks);
double AllreduceSeconds(double parameters, int ranks, double gbit_per_s, double latency_s);
double ExposedSeconds(double allreduce_s, double compute_s, double backward_fraction, int buckets, bool overlap);
double Efficiency(double compute_s, double exposed_s);

}  // namespace zdepth::dist

#endif  // ZDEPTH_SRC_DISTRIBUTED_SCALING_MODEL_H_
