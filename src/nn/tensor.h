#ifndef ZDEPTH_SRC_NN_TENSOR_H_
#define ZDEPTH_SRC_NN_TENSOR_H_

// NCHW tensors of the trainer. Shape legend used in every layer comment:
//   N batch, C channels, H rows, W columns; element (n, c, y, x) at ((n * C + c) * H + y) * W + x.
// A Tensor owns a grow-only aligned buffer, so re-shaping to a size seen before is free.

#include <cstddef>
#include <string>

#include "src/nn/aligned_buffer.h"

namespace zdepth::nn {

struct TensorShape {
  int n = 0, c = 0, h = 0, w = 0;

  std::size_t plane() const { return static_cast<std::size_t>(h) * w; }
  std::size_t image() const { return plane() * c; }
  std::size_t count() const { return image() * n; }
  bool operator==(const TensorShape& o) const { return n == o.n && c == o.c && h == o.h && w == o.w; }
  bool operator!=(const TensorShape& o) const { return !(*this == o); }
  std::string ToString() const {
    return "(" + std::to_string(n) + ", " + std::to_string(c) + ", " + std::to_string(h) + ", " +
           std::to_string(w) + ")";
  }
};

template <typename T>
struct Tensor {
  TensorShape shape;
  AlignedBuffer<T> buffer;

  Tensor() = default;
  explicit Tensor(const TensorShape& s) { Reshape(s); }

  void Reshape(const TensorShape& s) {
    shape = s;
    buffer.Resize(s.count());
  }
  void Zero() { buffer.Fill(T(0)); }
  T* data() { return buffer.data(); }
  const T* data() const { return buffer.data(); }
  std::size_t count() const { return shape.count(); }
  T& at(int n, int c, int y, int x) {
    return buffer[((static_cast<std::size_t>(n) * shape.c + c) * shape.h + y) * shape.w + x];
  }
  const T& at(int n, int c, int y, int x) const {
    return buffer[((static_cast<std::size_t>(n) * shape.c + c) * shape.h + y) * shape.w + x];
  }
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_TENSOR_H_
