#include "src/data/epoch_order.h"

#include <numeric>
#include <stdexcept>
#include <utility>

namespace zdepth {

std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a ^ (b * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::vector<int> EpochOrder(int count, std::uint64_t seed, std::int64_t epoch, bool shuffle) {
  if (count < 0) throw std::invalid_argument("EpochOrder: negative count");
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  if (!shuffle) return order;
  std::mt19937_64 rng(MixSeed(seed, static_cast<std::uint64_t>(epoch)));
  for (int i = 0; i + 1 < count; ++i) {
    const int j = i + static_cast<int>(rng() % static_cast<std::uint64_t>(count - i));
    std::swap(order[i], order[j]);
  }
  return order;
}

std::mt19937_64 SampleGenerator(std::uint64_t seed, std::int64_t epoch, std::int64_t position) {
  return std::mt19937_64(MixSeed(MixSeed(seed, static_cast<std::uint64_t>(epoch)), static_cast<std::uint64_t>(position)));
}

LoaderState NextLoaderState(const LoaderState& state, std::int64_t batches_per_epoch) {
  if (batches_per_epoch < 1) throw std::invalid_argument("NextLoaderState: an epoch needs at least one batch");
  LoaderState next = state;
  if (++next.batch >= batches_per_epoch) {
    next.batch = 0;
    ++next.epoch;
  }
  return next;
}

}  // namespace zdepth
