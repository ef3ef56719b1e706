#ifndef ZDEPTH_SRC_NN_PARAMETER_SET_H_
#define ZDEPTH_SRC_NN_PARAMETER_SET_H_

// All learnable tensors of one network in one flat buffer, their gradients in a second one
// with the same layout (llm.c style); Adam keeps its two moments in two more (src/nn/adam.h).
// Each tensor is a named entry (offset, shape), which is also what a checkpoint records.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "src/nn/aligned_buffer.h"

namespace zdepth::nn {

struct ParameterEntry {
  std::string name;         // e.g. "enc1a.weight"
  std::vector<int> shape;   // e.g. {32, 3, 7, 7}
  std::size_t offset = 0;   // into values / gradients
  std::size_t count = 0;
  // Glorot/Xavier fan-in and fan-out (0 for biases, which start at 0).
  int fan_in = 0, fan_out = 0;
};

template <typename T>
class ParameterSet {
 public:
  // Registers a tensor; valid until the first Allocate. Returns its index.
  int Add(const std::string& name, const std::vector<int>& shape, int fan_in, int fan_out);
  // Sizes values and gradients to the registered tensors (values 0).
  void Allocate();

  // Xavier/Glorot uniform, U(-a, a) with a = sqrt(6 / (fan_in + fan_out)) [Glorot & Bengio
  // 2010]; biases 0. A 64-bit Mersenne twister seeded with seed draws the tensors in
  // registration order, so a seed fixes the network.
  void InitGlorot(std::uint64_t seed);
  void ZeroGradients();

  std::size_t size() const { return total_; }
  const std::vector<ParameterEntry>& entries() const { return entries_; }
  T* values() { return values_.data(); }
  const T* values() const { return values_.data(); }
  T* gradients() { return gradients_.data(); }
  const T* gradients() const { return gradients_.data(); }
  T* value(int index) { return values_.data() + entries_[index].offset; }
  const T* value(int index) const { return values_.data() + entries_[index].offset; }
  T* gradient(int index) { return gradients_.data() + entries_[index].offset; }

  // A layer's backward reports each of its tensors once their gradients are final, so a
  // data-parallel trainer can start reducing them while the backward goes on
  // (src/distributed/gradient_buckets.h). No hook: nothing happens.
  using GradientReadyHook = std::function<void(int index)>;
  void set_gradient_ready_hook(GradientReadyHook hook) { gradient_ready_ = std::move(hook); }
  void GradientReady(int index) const {
    if (gradient_ready_) gradient_ready_(index);
  }

 private:
  GradientReadyHook gradient_ready_;
  std::vector<ParameterEntry> entries_;
  std::size_t total_ = 0;
  AlignedBuffer<T> values_;
  AlignedBuffer<T> gradients_;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_PARAMETER_SET_H_
