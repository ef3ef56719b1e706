#ifndef ZDEPTH_SRC_NN_LEARNING_RATE_SCHEDULE_H_
#define ZDEPTH_SRC_NN_LEARNING_RATE_SCHEDULE_H_

// Learning-rate schedules, lr(t) for the t-th update (t = 1, 2, ...; Adam's schedule hook).
//
// The paper's: initial learning rate 1e-4 "that decays after half of the training process"
// (Implementation Details). The paper gives no decay factor; halving (the default here) is a
// stated assumption, a flag of the trainer.
//   lr(t) = base                  for t <= total_steps / 2
//           base * decay_factor   after
//
// Godard et al.'s (monodepth, the schedule the paper's training otherwise follows): piecewise
// constant over the global step g = t - 1 (the count of updates made before this one), with
// boundaries b1 = floor(3/5 T) and b2 = floor(4/5 T) of the total step count T:
//   lr = base for g <= b1,  base / 2 for b1 < g <= b2,  base / 4 after.

#include <cstdint>
#include <stdexcept>
#include <string>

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

struct MonodepthSchedule {
  double base = 1e-4;
  std::int64_t total_steps = 1;

  double operator()(std::int64_t step) const {
    if (total_steps < 1 || !(base > 0.0))
      throw std::invalid_argument("MonodepthSchedule: base must be > 0, total_steps >= 1");
    const std::int64_t g = step - 1, b1 = 3 * total_steps / 5, b2 = 4 * total_steps / 5;
    return g <= b1 ? base : g <= b2 ? base * 0.5 : base * 0.25;
  }
};

enum class ScheduleKind { kPaper, kMonodepth };

// "paper" / "monodepth"; ParseScheduleKind returns false for other names.
inline std::string ScheduleKindName(ScheduleKind kind) {
  return kind == ScheduleKind::kPaper ? "paper" : "monodepth";
}
inline bool ParseScheduleKind(const std::string& name, ScheduleKind* kind) {
  if (name == "paper") *kind = ScheduleKind::kPaper;
  else if (name == "monodepth") *kind = ScheduleKind::kMonodepth;
  else return false;
  return true;
}

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_LEARNING_RATE_SCHEDULE_H_
