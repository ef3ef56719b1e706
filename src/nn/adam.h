#ifndef ZDEPTH_SRC_NN_ADAM_H_
#define ZDEPTH_SRC_NN_ADAM_H_

// Adam [Kingma & Ba 2015] over a ParameterSet; the two moments are flat buffers parallel to
// the parameters and gradients. Paper, "Implementation Details": beta1 0.9, beta2 0.999,
// initial learning rate 1e-4 "that decays after half of the training process".
//   m = b1 m + (1 - b1) g;  v = b2 v + (1 - b2) g^2
//   theta -= lr(t) * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)
// The learning rate at step t comes from a schedule hook (src/nn/learning_rate_schedule.h).

#include <cstdint>
#include <functional>

#include "src/nn/aligned_buffer.h"
#include "src/nn/parameter_set.h"

namespace zdepth::nn {

struct AdamOptions {
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

template <typename T>
class Adam {
 public:
  // lr(t) for t = 1, 2, ...: the learning rate of the t-th update.
  using Schedule = std::function<double(std::int64_t step)>;

  Adam(std::size_t parameter_count, Schedule schedule, AdamOptions options = AdamOptions());

  // One update of params from params.gradients(); returns the learning rate used.
  double Step(ParameterSet<T>* params);

  std::int64_t step() const { return step_; }
  const AdamOptions& options() const { return options_; }
  T* first_moment() { return m_.data(); }
  T* second_moment() { return v_.data(); }
  const T* first_moment() const { return m_.data(); }
  const T* second_moment() const { return v_.data(); }
  std::size_t size() const { return m_.size(); }
  // Restores the state saved in a checkpoint (moments are written through the accessors).
  void set_step(std::int64_t step) { step_ = step; }

 private:
  Schedule schedule_;
  AdamOptions options_;
  AlignedBuffer<T> m_, v_;
  std::int64_t step_ = 0;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_ADAM_H_
