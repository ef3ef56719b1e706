#ifndef ZDEPTH_SRC_DATA_EPOCH_ORDER_H_
#define ZDEPTH_SRC_DATA_EPOCH_ORDER_H_

// Which pairs a training batch holds and which augmentation draws they get, as pure
// functions of (seed, epoch, batch): the loader's whole state is the position of the next
// batch, so a checkpoint that stores it resumes the exact sequence of batches.
//
//   epoch e's order = Fisher-Yates shuffle of 0..N-1 by a 64-bit Mersenne twister seeded
//                     with Mix(seed, e), index i + rng() % (N - i) (identical with every
//                     standard library); identity order without shuffling;
//   batch b of epoch e = order[b B .. b B + B - 1]; an epoch has floor(N / B) batches
//                     (a last partial batch is dropped, every batch has B pairs);
//   the augmentation generator of the pair at epoch position p = mt19937_64(Mix(Mix(seed, e), p)).

#include <cstdint>
#include <random>
#include <vector>

namespace zdepth {

// SplitMix64 finaliser of a ^ (b * golden ratio): decorrelates nearby seeds.
std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b);

std::vector<int> EpochOrder(int count, std::uint64_t seed, std::int64_t epoch, bool shuffle);

std::mt19937_64 SampleGenerator(std::uint64_t seed, std::int64_t epoch, std::int64_t position);

struct LoaderState {
  std::int64_t epoch = 0;  // 0-based
  std::int64_t batch = 0;  // next batch within the epoch
  bool operator==(const LoaderState& o) const { return epoch == o.epoch && batch == o.batch; }
};

// The state after `state`, with batches_per_epoch >= 1 batches per epoch.
LoaderState NextLoaderState(const LoaderState& state, std::int64_t batches_per_epoch);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_DATA_EPOCH_ORDER_H_
