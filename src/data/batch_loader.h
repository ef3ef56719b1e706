#ifndef ZDEPTH_SRC_DATA_BATCH_LOADER_H_
#define ZDEPTH_SRC_DATA_BATCH_LOADER_H_

// Training batches of a StereoDataset (src/data/stereo_dataset.h) in the order of
// src/data/epoch_order.h, augmented as src/data/augmentation.h, and a prefetcher that
// decodes the next batches on a background thread while the caller trains on the current
// one. A batch is a pure function of (seed, loader state), so the prefetched sequence is the
// synchronous one and a resumed run sees the batches the interrupted run would have seen.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "src/data/augmentation.h"
#include "src/data/epoch_order.h"
#include "src/data/stereo_dataset.h"
#include "src/image/image.h"

namespace zdepth {

struct BatchLoaderOptions {
  int batch_size = 4;  // per rank
  int width = 512, height = 256;
  std::uint64_t seed = 1;
  bool shuffle = true;
  bool augment = true;
  AugmentationOptions augmentation;
  // Data-parallel training (issue 14): a step's global batch is the epoch positions
  // [b G, (b + 1) G), G = batch_size x ranks; rank r loads its slice [b G + r batch_size, ...
  // + batch_size). The augmentation draw depends on the epoch position only, so the pairs
  // and draws a step sees do not depend on how many ranks share it.
  int ranks = 1, rank = 0;
  // Not the paper's (train --hints, src/losses/hint_loss.h): every pair's left and right hint
  // maps at width x height, (dataset size, 2, height, width) width fractions; null: none. A
  // hint follows its pair through the flip-swap: left' = mirror(right hint), right' =
  // mirror(left hint), the disparities of the flipped pair (augmentation.h).
  const std::vector<float>* hints = nullptr;
};

struct LoadedBatch {
  LoaderState state;            // the position this batch was loaded from
  std::vector<int> indices;     // dataset indices, batch order
  std::vector<Image> left, right;
  std::vector<Image> left_hint, right_hint;  // (1, H, W) each, with options.hints
  double load_seconds = 0.0;    // decode + resize + augment time of this batch
};

// floor(dataset size / batch size), batch_size being the global batch (per-rank batch x
// ranks); throws InputError naming the list if that is 0.
std::int64_t BatchesPerEpoch(const StereoDataset& dataset, int batch_size);

// Loads batch state.batch of epoch state.epoch. Throws InputError for unreadable images and
// std::invalid_argument for hints of another size than the dataset's pairs at width x height.
LoadedBatch LoadBatch(const StereoDataset& dataset, const BatchLoaderOptions& options, const LoaderState& state);

class BatchPrefetcher {
 public:
  // depth >= 1: batches decoded ahead on one background thread; depth 0: Next() loads
  // synchronously on the caller's thread (for measuring what prefetching hides).
  BatchPrefetcher(const StereoDataset* dataset, const BatchLoaderOptions& options, LoaderState start, int depth);
  ~BatchPrefetcher();
  BatchPrefetcher(const BatchPrefetcher&) = delete;
  BatchPrefetcher& operator=(const BatchPrefetcher&) = delete;

  // The next batch; blocks until it is loaded. Rethrows a loading error of that batch.
  LoadedBatch Next();
  // Seconds Next() spent waiting for the background thread (or loading, for depth 0).
  double wait_seconds() const { return wait_seconds_; }

 private:
  void Run();

  const StereoDataset* dataset_;
  BatchLoaderOptions options_;
  std::int64_t batches_per_epoch_;
  int depth_;
  LoaderState next_;  // the next state to load (worker) or to hand out (synchronous)
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<LoadedBatch> ready_;
  std::exception_ptr error_;
  bool stop_ = false;
  double wait_seconds_ = 0.0;
  std::thread worker_;
};

}  // namespace zdepth

#endif  // ZDEPTH_SRC_DATA_BATCH_LOADER_H_
