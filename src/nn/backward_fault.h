#ifndef ZDEPTH_SRC_NN_BACKWARD_FAULT_H_
#define ZDEPTH_SRC_NN_BACKWARD_FAULT_H_

// Negative controls of the finite-difference checks (layer_gradcheck.h): a test-only fault
// that makes one layer kind's production backward return every gradient it writes off by
// the factor kBackwardFaultFactor (0.1 %, a thousand times the checks' tolerance), so the
// same check that passes the right backward must reject it. The fault sits in the double
// backward the checks verify (the float kernels are tested against that path), at the end
// of the function itself, not in a copy. Off unless a ScopedBackwardFault is alive; one
// relaxed atomic load per backward call otherwise.

#include <atomic>
#include <cstddef>
#include <string>

namespace zdepth::nn {

enum class BackwardFault { kNone, kConv, kUpsample, kConcat, kElu, kSigmoid };

constexpr double kBackwardFaultFactor = 1.001;

inline std::atomic<BackwardFault>& ActiveBackwardFault() {
  static std::atomic<BackwardFault> fault{BackwardFault::kNone};
  return fault;
}

inline bool BackwardFaultIs(BackwardFault kind) {
  return ActiveBackwardFault().load(std::memory_order_relaxed) == kind;
}

// grad (n) *= kBackwardFaultFactor if the fault of this kind is active.
template <typename T>
void ApplyBackwardFault(BackwardFault kind, T* grad, std::size_t n) {
  if (grad == nullptr || !BackwardFaultIs(kind)) return;
  for (std::size_t i = 0; i < n; ++i) grad[i] *= static_cast<T>(kBackwardFaultFactor);
}

class ScopedBackwardFault {
 public:
  explicit ScopedBackwardFault(BackwardFault kind) { ActiveBackwardFault().store(kind); }
  ~ScopedBackwardFault() { ActiveBackwardFault().store(BackwardFault::kNone); }
  ScopedBackwardFault(const ScopedBackwardFault&) = delete;
  ScopedBackwardFault& operator=(const ScopedBackwardFault&) = delete;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_BACKWARD_FAULT_H_
