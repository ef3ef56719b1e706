#ifndef ZDEPTH_SRC_NN_LEARNING_RATE_SCHEDULE_H_
#define ZDEPTH_SRC_NN_LEARNING_RATE_SCHEDULE_H_

// The paper's schedule: initial learning rate 1e-4 "that decays after half of the training
// process" (Implementation Details). The paper gives no decay factor; halving (the default
// here) is a stated assumption, a flag of the trainer.
//   lr(t) = base                  for t <= total_steps / 2
//           base * decay_factor   after

#include <cstdint>
#include <stdexcept>

namespace zdepth::nn {

struct HalfwayDecaySchedule {
  double base = 1e-4;
  std::int64_t total_steps = 1;
  double decay_factor = 0.5;

  double operator()(std::int64_t step) const {
    if (total_steps < 1 || !(base > 0.0) || !(decay_factor > 0.0))
      throw std::invalid_argument("HalfwayDecaySchedule: base and decay_factor must be > 0, total_steps >= 1");
    return 2 * step <= total_steps ? base : base * decay_factor;
  }
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_LEARNING_RATE_SCHEDULE_H_
