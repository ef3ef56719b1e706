// The data pipeline (src/data/): epoch orders are permutations fixed by (seed, epoch); the
// loader state resumes the exact batch sequence; the prefetch thread hands out the batches
// the synchronous loader makes; bad lists and images are errors naming the file.

#include "src/data/batch_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "src/data/augmentation.h"
#include "src/data/epoch_order.h"
#include "src/data/stereo_dataset.h"
#include "src/io/stereo_pair.h"
#include "tests/training_world.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

class DataLoaderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = (fs::temp_directory_path() / ("zdepth_data_" + std::to_string(getpid()))).string();
    world_ = testing::WriteTrainingWorld(root_, 6, 160, 80);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static std::string root_;
  static testing::TrainingWorld world_;
};
std::string DataLoaderTest::root_;
testing::TrainingWorld DataLoaderTest::world_;

void ExpectInputError(const std::function<void()>& f, const std::vector<std::string>& needles) {
  try {
    f();
    FAIL() << "no error";
  } catch (const InputError& e) {
    for (const std::string& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

TEST(EpochOrder, IsAPermutationFixedBySeedAndEpoch) {
  const std::vector<int> a = EpochOrder(50, 3, 0, true), b = EpochOrder(50, 3, 0, true);
  EXPECT_EQ(a, b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 50; ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_NE(a, EpochOrder(50, 3, 1, true));  // another epoch, another order
  EXPECT_NE(a, EpochOrder(50, 4, 0, true));  // another seed
  const std::vector<int> identity = EpochOrder(5, 3, 0, false);
  EXPECT_EQ(identity, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(EpochOrder, LoaderStatesWrapAtTheEpochEnd) {
  LoaderState s{2, 1};
  s = NextLoaderState(s, 3);
  EXPECT_EQ(s, (LoaderState{2, 2}));
  s = NextLoaderState(s, 3);
  EXPECT_EQ(s, (LoaderState{3, 0}));
  EXPECT_THROW(NextLoaderState(s, 0), std::invalid_argument);
}

TEST_F(DataLoaderTest, LoadsAndResizesEveryListedPair) {
  const StereoDataset d = StereoDataset::Open(world_.root, world_.train_list);
  ASSERT_EQ(d.size(), 6);
  const StereoSample s = d.Load(2, 128, 64);
  EXPECT_EQ(s.left.width, 128);
  EXPECT_EQ(s.left.height, 64);
  EXPECT_EQ(s.left.channels, 3);
  EXPECT_EQ(s.full_width, 160);
  EXPECT_EQ(s.full_height, 80);
  // Area resizing preserves the mean (to 8-bit rounding of the file).
  const Image full = LoadImageFile(d.LeftPath(2), "left");
  EXPECT_NEAR(MeanIntensity(s.left), MeanIntensity(full), 2e-3);
}

TEST_F(DataLoaderTest, PrefetchedBatchesEqualSynchronousOnesAndResumeFromAState) {
  const StereoDataset d = StereoDataset::Open(world_.root, world_.train_list);
  const BatchLoaderOptions o{2, 128, 64, 9, true, true, {}};
  BatchPrefetcher sync(&d, o, {}, 0), ahead(&d, o, {}, 2);
  std::vector<LoadedBatch> reference;
  std::set<int> seen_epoch0;
  for (int k = 0; k < 7; ++k) {
    LoadedBatch a = sync.Next(), b = ahead.Next();
    EXPECT_EQ(a.state, b.state);
    EXPECT_EQ(a.indices, b.indices);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(a.left[i].data, b.left[i].data);
      EXPECT_EQ(a.right[i].data, b.right[i].data);
    }
    if (a.state.epoch == 0) seen_epoch0.insert(a.indices.begin(), a.indices.end());
    reference.push_back(std::move(a));
  }
  // 6 pairs, batches of 2: 3 batches per epoch, every pair once per epoch.
  EXPECT_EQ(reference[3].state, (LoaderState{1, 0}));
  EXPECT_EQ(seen_epoch0.size(), 6u);
  // A loader started from batch 4's state continues exactly there.
  BatchPrefetcher resumed(&d, o, reference[4].state, 2);
  for (int k = 4; k < 7; ++k) {
    const LoadedBatch r = resumed.Next();
    EXPECT_EQ(r.indices, reference[k].indices);
    EXPECT_EQ(r.left[1].data, reference[k].left[1].data);
  }
  // Augmentation changes the images, and draws differ between epochs.
  const LoadedBatch plain = LoadBatch(d, {2, 128, 64, 9, true, false, {}}, reference[0].state);
  bool changed = false;
  for (int i = 0; i < 2; ++i) changed = changed || plain.left[i].data != reference[0].left[i].data;
  EXPECT_TRUE(changed);
}

// Hints (train --hints) follow their pair: unflipped, the pair's own maps; flip-swapped (seen in
// the images: left' = mirror(right)), left' = mirror(right hint) and right' = mirror(left hint).
// Each hint value encodes (pair, view, x, y), so a wrong pair, view or column shows.
TEST_F(DataLoaderTest, HintsFollowTheirPairThroughTheFlipSwap) {
  const StereoDataset d = StereoDataset::Open(world_.root, world_.train_list);
  const int w = 128, h = 64;
  std::vector<float> hints(2 * static_cast<std::size_t>(d.size()) * w * h);
  auto value = [&](int pair, int view, int x, int y) { return 1.0f + pair * 1000.0f + view * 500.0f + x + y / 100.0f; };
  for (int pair = 0; pair < d.size(); ++pair)
    for (int view = 0; view < 2; ++view)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) hints[((2 * pair + view) * h + y) * static_cast<std::size_t>(w) + x] = value(pair, view, x, y);
  BatchLoaderOptions o{2, w, h, 9, true, true, {}};
  o.augmentation.colour_probability = 0.0;  // the images then show the flip exactly
  o.hints = &hints;
  int flipped = 0, kept = 0;
  LoaderState state;
  for (int k = 0; k < 6; ++k, state = NextLoaderState(state, 3)) {
    const LoadedBatch b = LoadBatch(d, o, state);
    ASSERT_EQ(b.left_hint.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      const StereoSample s = d.Load(b.indices[i], w, h);
      Image mirrored = s.right;
      MirrorHorizontally(&mirrored);
      const bool flip = b.left[i].data == mirrored.data;
      ASSERT_TRUE(flip || b.left[i].data == s.left.data);
      flip ? ++flipped : ++kept;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          EXPECT_EQ(b.left_hint[i].at(0, y, x), flip ? value(b.indices[i], 1, w - 1 - x, y) : value(b.indices[i], 0, x, y));
          EXPECT_EQ(b.right_hint[i].at(0, y, x), flip ? value(b.indices[i], 0, w - 1 - x, y) : value(b.indices[i], 1, x, y));
        }
    }
  }
  EXPECT_GT(flipped, 0);
  EXPECT_GT(kept, 0);
  // Hints of another size than the list's pairs at the load size are an error.
  const std::vector<float> short_stack(hints.begin(), hints.end() - 1);
  o.hints = &short_stack;
  EXPECT_THROW(LoadBatch(d, o, {}), std::invalid_argument);
}

TEST_F(DataLoaderTest, AMissingListOrImageIsAnErrorNamingIt) {
  ExpectInputError([&] { StereoDataset::Open(world_.root, root_ + "/nope.txt"); }, {"nope.txt"});
  const std::string list = root_ + "/missing_image.txt";
  std::ofstream(list) << world_.entries[0].left << " " << world_.entries[0].right << "\n"
                      << "2011_09_26/2011_09_26_drive_0001_sync/image_02/data/0000000099.png "
                      << world_.entries[1].right << "\n";
  ExpectInputError([&] { StereoDataset::Open(world_.root, list); }, {"missing_image.txt", "line 2", "0000000099.png"});
}

TEST_F(DataLoaderTest, AnUnreadableImageOrMismatchedViewsAreErrorsNamingTheFile) {
  const std::string bad = "bad/image_02/data/0000000000.png";
  fs::create_directories(root_ + "/bad/image_02/data");
  std::ofstream(root_ + "/" + bad) << "this is not a PNG";
  const StereoDataset unreadable(root_, "test", {{bad, world_.entries[0].right, 1}});
  ExpectInputError([&] { unreadable.Load(0, 128, 64); }, {bad});
  // Through the prefetch thread the error reaches the caller of Next().
  BatchPrefetcher loader(&unreadable, {1, 128, 64, 1, true, true, {}}, {}, 2);
  ExpectInputError([&] { loader.Next(); }, {bad});

  const std::string small = root_ + "/small.png";
  cv::imwrite(small, cv::Mat(40, 70, CV_8UC3, cv::Scalar(10, 20, 30)));
  const StereoDataset mismatched(root_, "test", {{world_.entries[0].left, "small.png", 1}});
  ExpectInputError([&] { mismatched.Load(0, 128, 64); }, {"small.png", "70x40", "160x80"});
}

TEST_F(DataLoaderTest, AListShorterThanOneBatchIsAnError) {
  const StereoDataset d = StereoDataset::Open(world_.root, world_.val_list);  // 2 pairs
  ExpectInputError([&] { BatchesPerEpoch(d, 4); }, {"val_files.txt", "fewer than one batch of 4"});
  EXPECT_EQ(BatchesPerEpoch(d, 2), 1);
}

}  // namespace
}  // namespace zdepth

namespace zdepth {
namespace {

// Data-parallel shards (issue 14): rank r of N with batch B loads positions [b N B + r B,
// ... + B) of the epoch order, with the augmentation of those positions, so the ranks'
// batches put together are the one-process batch of N B.
TEST_F(DataLoaderTest, RankShardsOfAGlobalBatchAreTheOneProcessBatch) {
  const StereoDataset d = StereoDataset::Open(world_.root, world_.train_list);
  const BatchLoaderOptions whole{4, 128, 64, 9, true, true, {}};
  BatchLoaderOptions shard = whole;
  shard.batch_size = 2;
  shard.ranks = 2;
  for (const LoaderState state : {LoaderState{0, 0}, LoaderState{3, 0}}) {
    const LoadedBatch all = LoadBatch(d, whole, state);
    for (int rank = 0; rank < 2; ++rank) {
      shard.rank = rank;
      const LoadedBatch part = LoadBatch(d, shard, state);
      ASSERT_EQ(part.indices.size(), 2u);
      for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(part.indices[i], all.indices[2 * rank + i]);
        EXPECT_EQ(part.left[i].data, all.left[2 * rank + i].data) << "the augmentation follows the position";
        EXPECT_EQ(part.right[i].data, all.right[2 * rank + i].data);
      }
    }
  }
  // The two ranks' slices are disjoint.
  shard.rank = 0;
  const LoadedBatch r0 = LoadBatch(d, shard, {});
  shard.rank = 1;
  const LoadedBatch r1 = LoadBatch(d, shard, {});
  for (int a : r0.indices)
    for (int b : r1.indices) EXPECT_NE(a, b);
  // An epoch has floor(6 / global batch) steps.
  EXPECT_EQ(BatchesPerEpoch(d, shard.batch_size * shard.ranks), 1);
  shard.rank = 2;
  EXPECT_THROW(LoadBatch(d, shard, {}), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
