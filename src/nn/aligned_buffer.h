#ifndef ZDEPTH_SRC_NN_ALIGNED_BUFFER_H_
#define ZDEPTH_SRC_NN_ALIGNED_BUFFER_H_

// Owning, 64-byte aligned, uninitialised-on-growth storage for the trainer's flat buffers
// (parameters, activations, workspaces). 64 bytes is one cache line and one AVX-512 vector,
// independent of EIGEN_MAX_ALIGN_BYTES (pinned to 16 for the Ceres ABI, see CMakeLists).
//
// Grow-only: Reserve(n) reallocates only when n exceeds the capacity, so a workspace sized by
// the first training step is reused by every later step without touching the heap.
//
// Buffers of 2 MB and more are aligned to 2 MB and marked MADV_HUGEPAGE: the convolution
// kernels stream rows of many channel planes at once, and with 4 KB pages those touch more
// pages than the L1 TLB holds (Linux backs them with transparent huge pages when the system
// setting is "madvise" or "always").

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

namespace zdepth::nn {

template <typename T>
class AlignedBuffer {
 public:
  static constexpr std::size_t kAlignment = 64;
  static constexpr std::size_t kHugePage = std::size_t(2) << 20;
  static constexpr std::size_t kHugeThreshold = std::size_t(2) << 20;

  AlignedBuffer() = default;
  explicit AlignedBuffer(std::size_t n) { Resize(n); }
  AlignedBuffer(const AlignedBuffer& other) { *this = other; }
  AlignedBuffer(AlignedBuffer&& other) noexcept { Swap(other); }
  AlignedBuffer& operator=(const AlignedBuffer& other) {
    if (this != &other) {
      Resize(other.size_);
      if (size_ > 0) std::memcpy(data_, other.data_, size_ * sizeof(T));
    }
    return *this;
  }
  AlignedBuffer& operator=(AlignedBuffer&& other) noexcept {
    Swap(other);
    return *this;
  }
  ~AlignedBuffer() { std::free(data_); }

  // Makes room for n elements (keeps the first min(size, n) values); size() becomes n.
  void Resize(std::size_t n) {
    Reserve(n);
    size_ = n;
  }
  void Reserve(std::size_t n) {
    if (n <= capacity_) return;
    const std::size_t bytes = n * sizeof(T);
    const bool huge = bytes >= kHugeThreshold;
    void* raw = nullptr;
    if (posix_memalign(&raw, huge ? kHugePage : kAlignment, bytes) != 0) throw std::bad_alloc();
    T* fresh = static_cast<T*>(raw);
    if (huge) madvise(fresh, bytes, MADV_HUGEPAGE);  // a hint: failure only costs speed
    if (size_ > 0) std::memcpy(fresh, data_, size_ * sizeof(T));
    std::free(data_);
    data_ = fresh;
    capacity_ = n;
    ++allocations_;
  }
  void Fill(T value) {
    for (std::size_t i = 0; i < size_; ++i) data_[i] = value;
  }
  void Swap(AlignedBuffer& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
    std::swap(allocations_, other.allocations_);
  }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  // How often the heap was touched: lets tests prove that a second step reuses everything.
  std::size_t allocations() const { return allocations_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
  std::size_t allocations_ = 0;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_ALIGNED_BUFFER_H_
