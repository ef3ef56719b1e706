// The loss-landscape statistics pooled over the pairs of a KITTI 2015 folder
// (src/landscape/pooled_landscape.h, kitti2015_pairs.h): KITTI's uint16 x 256 GT is read
// as disparity, pooled figures are the sums of the pairs' figures with each pair's own
// texture tertiles, and bad folders fail naming the file.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/image/cv_convert.h"
#include "src/image/image.h"
#include "src/io/stereo_pair.h"
#include "src/landscape/disparity_sweep.h"
#include "src/landscape/kitti2015_pairs.h"
#include "src/landscape/landscape_statistics.h"
#include "src/landscape/loss_curves.h"
#include "src/landscape/pooled_landscape.h"
#include "tests/test_images.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

constexpr int kWidth = 160;
constexpr int kHeight = 96;

// A KITTI 2015 folder below the system's temp folder, removed with the fixture.
class KittiFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("zdepth_landscape_pooled_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    for (const char* sub : {"image_2", "image_3", "disp_noc_0"}) fs::create_directories(root_ / "training" / sub);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string File(const char* sub, const std::string& id) const {
    return (root_ / "training" / sub / (id + ".png")).string();
  }
  void WriteView(const char* sub, const std::string& id, const Image& view) const {
    ASSERT_TRUE(cv::imwrite(File(sub, id), ToMat8U(view)));
  }
  void WriteGt(const std::string& id, const cv::Mat& stored) const {
    ASSERT_EQ(stored.type(), CV_16UC1);
    ASSERT_TRUE(cv::imwrite(File("disp_noc_0", id), stored));
  }
  // GT stored as uint16 `value` everywhere except the first `unknown_columns` columns (0).
  static cv::Mat UniformGt(uint16_t value, int unknown_columns = 0) {
    cv::Mat stored(kHeight, kWidth, CV_16UC1, cv::Scalar(value));
    stored.colRange(0, unknown_columns).setTo(0);
    return stored;
  }

  fs::path root_;
};

TEST(Kitti2015Pairs, EvenlySpacedPositionsSpanTheFolder) {
  // floor(i * 200 / 20) = 10 i.
  const std::vector<size_t> twenty = EvenlySpacedPositions(200, 20);
  ASSERT_EQ(twenty.size(), 20u);
  for (size_t i = 0; i < 20; ++i) EXPECT_EQ(twenty[i], 10 * i);
  // floor(0 / 3), floor(10 / 3), floor(20 / 3).
  EXPECT_EQ(EvenlySpacedPositions(10, 3), (std::vector<size_t>{0, 3, 6}));
  EXPECT_EQ(EvenlySpacedPositions(4, 4), (std::vector<size_t>{0, 1, 2, 3}));
  EXPECT_EQ(ErrorOf([] { EvenlySpacedPositions(4, 5); }), "--pairs 5 exceeds the 4 pairs available");
  EXPECT_EQ(ErrorOf([] { EvenlySpacedPositions(4, 0); }), "--pairs 0 must be at least 1");
}

TEST_F(KittiFolder, Uint16GtIsReadAsDisparityTimes256WithZeroUnknown) {
  const Image view = testing::TexturedImage(kWidth, kHeight, 3, 1);
  WriteView("image_2", "000000_10", view);
  WriteView("image_3", "000000_10", view);
  // 2x2 blocks of one stored value, so nearest-neighbour halving keeps each block's value.
  cv::Mat stored = UniformGt(768);                                 // 768 / 256 = 3 px
  stored(cv::Rect(10, 20, 2, 2)).setTo(1600);                      // 6.25 px
  stored(cv::Rect(40, 20, 2, 2)).setTo(1);                         // 1/256 px
  stored(cv::Rect(60, 20, 2, 2)).setTo(65535);                     // 255.99609375 px
  stored(cv::Rect(80, 20, 2, 2)).setTo(0);                         // unknown
  WriteGt("000000_10", stored);

  const Kitti2015Selection full = SelectKitti2015Pairs(root_.string(), 1, 1.0);
  ASSERT_EQ(full.pairs.size(), 1u);
  EXPECT_EQ(full.pairs[0].name, "000000_10");
  EXPECT_EQ(full.pairs[0].options.gt_scale, 256.0);
  const StereoPair pair = LoadStereoPair(full.pairs[0].options);
  EXPECT_FLOAT_EQ(pair.gt.at(0, 0, 0), 3.0f);
  EXPECT_FLOAT_EQ(pair.gt.at(0, 21, 11), 6.25f);
  EXPECT_FLOAT_EQ(pair.gt.at(0, 20, 40), 0.00390625f);
  EXPECT_FLOAT_EQ(pair.gt.at(0, 20, 61), 255.99609375f);
  EXPECT_FLOAT_EQ(pair.gt.at(0, 21, 81), 0.0f);
  EXPECT_EQ(CountValidGt(pair.gt), static_cast<size_t>(kWidth * kHeight - 4));

  // Half size: the block at (10, 20) lands on (5, 10) and disparities halve with the width.
  const Kitti2015Selection half = SelectKitti2015Pairs(root_.string(), 1, 0.5);
  const StereoPair small = LoadStereoPair(half.pairs[0].options);
  ASSERT_EQ(small.gt.width, kWidth / 2);
  EXPECT_FLOAT_EQ(small.gt.at(0, 10, 5), 3.125f);
  EXPECT_FLOAT_EQ(small.gt.at(0, 0, 0), 1.5f);
  EXPECT_FLOAT_EQ(small.gt.at(0, 10, 40), 0.0f);
}

TEST_F(KittiFolder, PooledFiguresAreTheSumsOfThePairsWithTheirOwnTertiles) {
  // Pair 000000_10: the right view is the left shifted by exactly 3 px and the GT says 3,
  // so L1 is 0 only at d = 3: every drawn pixel has its L1 minimum on the GT.
  const Image left0 = testing::TexturedImage(kWidth, kHeight, 3, 11);
  WriteView("image_2", "000000_10", left0);
  WriteView("image_3", "000000_10", testing::ShiftLeftByDisparity(left0, 3));
  WriteGt("000000_10", UniformGt(3 * 256, 50));
  // Pair 000001_10: an unrelated right view with GT 6 px, so its curves say little.
  WriteView("image_2", "000001_10", testing::TexturedImage(kWidth, kHeight, 3, 12));
  WriteView("image_3", "000001_10", testing::TexturedImage(kWidth, kHeight, 3, 13));
  WriteGt("000001_10", UniformGt(6 * 256));

  const Kitti2015Selection selection = SelectKitti2015Pairs(root_.string(), 2, 1.0);
  ASSERT_EQ(selection.available, 2u);
  DrawOptions draw;
  draw.pixels = 10;
  SweepRequest request;  // 0 .. max GT 6 + margin 8 = 14 px at 0.25: 57 samples
  const PooledLandscape pooled = AnalysePooled(selection.pairs, request, draw);
  EXPECT_EQ(pooled.sweep.count, 57);
  EXPECT_DOUBLE_EQ(pooled.sweep.d_last(), 14.0);
  // Candidates: the interior 96 x 32 window of 160 x 96 (border 32), minus the unknown
  // columns 0..49 of pair 0 (interior columns 32..49, 18 of them).
  EXPECT_EQ(pooled.candidates, (std::vector<int>{(96 - 18) * 32, 96 * 32}));
  ASSERT_EQ(pooled.records.size(), 20u);

  // Each pair alone, as the single-pair run analyses it, on the hand-made sweep.
  const DisparitySweep sweep = MakeSweep(0.0, 14.0, 0.25);
  std::vector<std::vector<PixelRecord>> alone;
  for (const NamedPair& p : selection.pairs) {
    const StereoPair pair = LoadStereoPair(p.options);
    alone.push_back(AnalysePair(pair, LandscapeImages::FromPair(pair.left, pair.right), sweep, draw));
  }
  for (int i = 0; i < 20; ++i) {
    const PixelRecord& r = pooled.records[i];
    const PixelRecord& a = alone[i / 10][i % 10];
    EXPECT_EQ(r.pair, i / 10) << i;
    EXPECT_DOUBLE_EQ(r.site.gt, i < 10 ? 3.0 : 6.0) << i;
    EXPECT_EQ(r.site.x, a.site.x) << i;
    EXPECT_EQ(r.site.y, a.site.y) << i;
    EXPECT_EQ(r.texture_class, a.texture_class) << i;
    EXPECT_EQ(r.shape[kZnccMultiScale].argmin_d, a.shape[kZnccMultiScale].argmin_d) << i;
  }

  const auto all = [](const PixelRecord&) { return true; };
  EXPECT_DOUBLE_EQ(Summarise(alone[0], kL1, all).argmin_within_1px, 1.0);
  for (int l = 0; l < kNumLosses; ++l) {
    for (int c = -1; c < 3; ++c) {
      const auto keep = [c](const PixelRecord& r) { return c < 0 || r.texture_class == c; };
      const ShapeSummary p = Summarise(pooled.records, l, keep);
      const ShapeSummary a0 = Summarise(alone[0], l, keep), a1 = Summarise(alone[1], l, keep);
      ASSERT_EQ(p.pixels, a0.pixels + a1.pixels) << l << " " << c;
      EXPECT_NEAR(p.argmin_within_1px * p.pixels, a0.argmin_within_1px * a0.pixels + a1.argmin_within_1px * a1.pixels,
                  1e-9)
          << l << " " << c;
      EXPECT_NEAR(p.mean_local_minima * p.pixels, a0.mean_local_minima * a0.pixels + a1.mean_local_minima * a1.pixels,
                  1e-9)
          << l << " " << c;
      EXPECT_NEAR(p.basin_width_px * p.pixels, a0.basin_width_px * a0.pixels + a1.basin_width_px * a1.pixels, 1e-9)
          << l << " " << c;
    }
  }
  // Tertiles within each pair: ranks r = 0..9 of a pair go to floor(3 r / 10), i.e. 4 low,
  // 3 mid, 3 high per pair, 8 / 6 / 6 pooled (ranking the 20 pooled pixels would give 7 / 7 / 6).
  int count[3] = {0, 0, 0};
  for (const PixelRecord& r : pooled.records) ++count[r.texture_class];
  EXPECT_EQ(count[kLowTexture], 8);
  EXPECT_EQ(count[kMidTexture], 6);
  EXPECT_EQ(count[kHighTexture], 6);
}

TEST_F(KittiFolder, BadFoldersAreNamed) {
  const std::string missing = (root_ / "nowhere").string();
  EXPECT_EQ(ErrorOf([&] { SelectKitti2015Pairs(missing, 1, 1.0); }),
            "ground truth folder '" + missing + "/training/disp_noc_0': no such directory");
  EXPECT_EQ(ErrorOf([&] { SelectKitti2015Pairs(root_.string(), 1, 1.0); }),
            "ground truth folder '" + (root_ / "training/disp_noc_0").string() + "': no <6 digits>_10.png file");

  const Image view = testing::TexturedImage(kWidth, kHeight, 3, 1);
  WriteView("image_2", "000000_10", view);
  WriteView("image_3", "000000_10", view);
  WriteGt("000000_10", UniformGt(768));
  EXPECT_EQ(ErrorOf([&] { SelectKitti2015Pairs(root_.string(), 2, 1.0); }),
            "ground truth folder '" + (root_ / "training/disp_noc_0").string() +
                "': --pairs 2 exceeds the 1 pairs available");

  // A second pair whose right view is narrower, and a third without a right view: both
  // fail before any curve is evaluated, naming the file.
  WriteView("image_2", "000001_10", view);
  WriteView("image_3", "000001_10", testing::TexturedImage(kWidth - 2, kHeight, 3, 1));
  WriteGt("000001_10", UniformGt(768));
  DrawOptions draw;
  draw.pixels = 10;
  const Kitti2015Selection two = SelectKitti2015Pairs(root_.string(), 2, 1.0);
  EXPECT_EQ(ErrorOf([&] { AnalysePooled(two.pairs, SweepRequest(), draw); }),
            "right image '" + File("image_3", "000001_10") + "': size 158x96 differs from left image '" +
                File("image_2", "000001_10") + "' (160x96)");
  fs::remove(File("image_3", "000001_10"));
  EXPECT_EQ(ErrorOf([&] { AnalysePooled(two.pairs, SweepRequest(), draw); }),
            "right image '" + File("image_3", "000001_10") + "': no such file");
  // A GT of another size than its views.
  WriteView("image_3", "000001_10", view);
  WriteGt("000001_10", cv::Mat(kHeight, kWidth + 4, CV_16UC1, cv::Scalar(768)));
  EXPECT_EQ(ErrorOf([&] { AnalysePooled(two.pairs, SweepRequest(), draw); }),
            "ground truth '" + File("disp_noc_0", "000001_10") + "': size 164x96 differs from the left image's 160x96");
  // More pixels than a pair has candidates: the pair's GT file is named.
  WriteGt("000001_10", UniformGt(768));
  draw.pixels = 96 * 32 + 1;
  EXPECT_EQ(ErrorOf([&] { AnalysePooled(two.pairs, SweepRequest(), draw); }),
            "ground truth '" + File("disp_noc_0", "000000_10") + "': --pixels 3073 exceeds the 3072 pixels with "
            "known GT inside the sweep and away from the border");
  EXPECT_EQ(ErrorOf([&] { AnalysePooled({}, SweepRequest(), draw); }), "no stereo pair to analyse");
}

}  // namespace
}  // namespace zdepth
