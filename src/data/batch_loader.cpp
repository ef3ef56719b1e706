#include "src/data/batch_loader.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "src/io/stereo_pair.h"

namespace zdepth {

namespace {
double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Map `view` (0 left, 1 right) of pair `index` of a (size, 2, H, W) hint stack.
Image HintMap(const std::vector<float>& hints, int index, int view, int width, int height) {
  Image map(width, height, 1);
  const std::size_t plane = static_cast<std::size_t>(width) * height;
  const auto first = hints.begin() + static_cast<std::ptrdiff_t>((2 * static_cast<std::size_t>(index) + view) * plane);
  std::copy(first, first + static_cast<std::ptrdiff_t>(plane), map.data.begin());
  return map;
}
}  // namespace

std::int64_t BatchesPerEpoch(const StereoDataset& dataset, int batch_size) {
  if (batch_size < 1) throw InputError("--batch_size must be >= 1, got " + std::to_string(batch_size));
  const std::int64_t n = dataset.size() / batch_size;
  if (n < 1)
    throw InputError("file list '" + dataset.list_name() + "' has " + std::to_string(dataset.size()) +
                     " pairs, fewer than one batch of " + std::to_string(batch_size));
  return n;
}

LoadedBatch LoadBatch(const StereoDataset& dataset, const BatchLoaderOptions& o, const LoaderState& state) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<int> order = EpochOrder(dataset.size(), o.seed, state.epoch, o.shuffle);
  LoadedBatch b;
  b.state = state;
  if (o.ranks < 1 || o.rank < 0 || o.rank >= o.ranks)
    throw std::invalid_argument("LoadBatch: rank " + std::to_string(o.rank) + " of " + std::to_string(o.ranks));
  const std::size_t hint_values = 2 * static_cast<std::size_t>(dataset.size()) * o.width * o.height;
  if (o.hints != nullptr && o.hints->size() != hint_values)
    throw std::invalid_argument("LoadBatch: the hints hold " + std::to_string(o.hints->size()) + " values, not " +
                                std::to_string(hint_values) + " (2 maps of " + std::to_string(o.width) + "x" +
                                std::to_string(o.height) + " for each of the list's " +
                                std::to_string(dataset.size()) + " pairs)");
  for (int k = 0; k < o.batch_size; ++k) {
    const std::int64_t position =
        state.batch * static_cast<std::int64_t>(o.batch_size) * o.ranks + static_cast<std::int64_t>(o.rank) * o.batch_size + k;
    const int index = order.at(position);
    StereoSample s = dataset.Load(index, o.width, o.height);
    Image left_hint, right_hint;
    if (o.hints != nullptr) {
      left_hint = HintMap(*o.hints, index, 0, o.width, o.height);
      right_hint = HintMap(*o.hints, index, 1, o.width, o.height);
    }
    if (o.augment) {
      std::mt19937_64 rng = SampleGenerator(o.seed, state.epoch, position);
      const AugmentationDraw draw = DrawAugmentation(o.augmentation, &rng);
      Augment(draw, &s.left, &s.right);
      if (o.hints != nullptr && draw.flip_swap) FlipSwap(&left_hint, &right_hint);
    }
    if (o.hints != nullptr) {
      b.left_hint.push_back(std::move(left_hint));
      b.right_hint.push_back(std::move(right_hint));
    }
    b.indices.push_back(index);
    b.left.push_back(std::move(s.left));
    b.right.push_back(std::move(s.right));
  }
  b.load_seconds = Seconds(start);
  return b;
}

BatchPrefetcher::BatchPrefetcher(const StereoDataset* dataset, const BatchLoaderOptions& options, LoaderState start,
                                 int depth)
    : dataset_(dataset),
      options_(options),
      batches_per_epoch_(BatchesPerEpoch(*dataset, options.batch_size * options.ranks)),
      depth_(depth),
      next_(start) {
  if (depth_ > 0) worker_ = std::thread([this] { Run(); });
}

BatchPrefetcher::~BatchPrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void BatchPrefetcher::Run() {
  for (;;) {
    LoaderState state;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return stop_ || static_cast<int>(ready_.size()) < depth_; });
      if (stop_ || error_) return;
      state = next_;
      next_ = NextLoaderState(next_, batches_per_epoch_);
    }
    try {
      LoadedBatch b = LoadBatch(*dataset_, options_, state);
      std::lock_guard<std::mutex> lock(mutex_);
      ready_.push_back(std::move(b));
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
    }
    changed_.notify_all();
  }
}

LoadedBatch BatchPrefetcher::Next() {
  const auto start = std::chrono::steady_clock::now();
  if (depth_ == 0) {
    LoadedBatch b = LoadBatch(*dataset_, options_, next_);
    next_ = NextLoaderState(next_, batches_per_epoch_);
    wait_seconds_ += Seconds(start);
    return b;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !ready_.empty() || error_; });
  if (ready_.empty()) std::rethrow_exception(error_);
  LoadedBatch b = std::move(ready_.front());
  ready_.pop_front();
  lock.unlock();
  changed_.notify_all();
  wait_seconds_ += Seconds(start);
  return b;
}

}  // namespace zdepth
