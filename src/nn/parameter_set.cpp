#include "src/nn/parameter_set.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace zdepth::nn {

template <typename T>
int ParameterSet<T>::Add(const std::string& name, const std::vector<int>& shape, int fan_in, int fan_out) {
  if (values_.size() > 0) throw std::logic_error("ParameterSet::Add after Allocate: " + name);
  ParameterEntry e;
  e.name = name;
  e.shape = shape;
  e.offset = total_;
  e.count = 1;
  for (int d : shape) e.count *= static_cast<std::size_t>(d);
  e.fan_in = fan_in;
  e.fan_out = fan_out;
  total_ += e.count;
  entries_.push_back(e);
  return static_cast<int>(entries_.size()) - 1;
}

template <typename T>
void ParameterSet<T>::Allocate() {
  values_.Resize(total_);
  gradients_.Resize(total_);
  values_.Fill(T(0));
  gradients_.Fill(T(0));
}

template <typename T>
void ParameterSet<T>::ZeroGradients() {
  // 38 M floats for both paper networks: split between the threads.
  const std::int64_t n = static_cast<std::int64_t>(total_);
  T* g = gradients_.data();
#pragma omp parallel for schedule(static) if (n > 65536)
  for (std::int64_t i = 0; i < n; ++i) g[i] = T(0);
}

template <typename T>
void ParameterSet<T>::InitGlorot(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (const ParameterEntry& e : entries_) {
    T* v = values_.data() + e.offset;
    if (e.fan_in + e.fan_out == 0) {
      for (std::size_t i = 0; i < e.count; ++i) v[i] = T(0);
      continue;
    }
    const double a = std::sqrt(6.0 / (e.fan_in + e.fan_out));
    for (std::size_t i = 0; i < e.count; ++i) {
      // 53 random bits -> [0, 1): the same numbers with any standard library.
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      v[i] = static_cast<T>((2.0 * u - 1.0) * a);
    }
  }
}

template class ParameterSet<float>;
template class ParameterSet<double>;

}  // namespace zdepth::nn
