// The confidence figure (src/viz/confidence_figure.h) on the evaluation fixture's world
// (tests/eval_kitti_fixture.h: 64x24 images, f B = 16, a wall at 8 m on rows 8..23, so the GT
// disparity there is 16 / 8 = 2 px) with hand-made run outputs at a 32x16 "network size":
//   run A: disparity 2/64 of the width (2 px, equal to the GT), confidence 1 on columns
//          0..15 and 0 on 16..31, pm_confidence 0.25 on columns 0..15 and 0.6 on 16..31;
//   run B: disparity 4/64 (4 px), so every row's shared range is 0..4 px.
// With --tile_width 128 tiles are 128 x 48 (the input's 64:24 aspect) and network column x
// covers tile columns 4x..4x+3; tile column 20 lies inside network column 4 (left half),
// tile column 108 inside network column 26 (right half).

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "src/io/stereo_pair.h"
#include "src/kitti/npy.h"
#include "src/viz/confidence_figure.h"
#include "tests/eval_kitti_fixture.h"
#include "tests/kitti_test_files.h"

namespace zdepth {
namespace {

using testing::ErrorOf;

constexpr int kNetW = 32, kNetH = 16;

Image Map(float left, float right) {
  Image m(kNetW, kNetH, 1);
  for (int y = 0; y < kNetH; ++y)
    for (int x = 0; x < kNetW; ++x) m.at(0, y, x) = x < kNetW / 2 ? left : right;
  return m;
}

void WriteRun(const std::string& dir, int count, float disparity, bool with_confidence) {
  std::filesystem::create_directories(dir);
  std::vector<Image> d(count, Map(disparity, disparity)), c(count, Map(1.0f, 0.0f)), pm(count, Map(0.25f, 0.6f));
  kitti::WriteNpyFloatStack(dir + "/disparities.npy", kitti::StackImages(d));
  if (!with_confidence) return;
  kitti::WriteNpyFloatStack(dir + "/confidences.npy", kitti::StackImages(c));
  kitti::WriteNpyFloatStack(dir + "/pm_confidences.npy", kitti::StackImages(pm));
}

class ConfidenceFigureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::WriteEvalFixture(dir_.File("world"));
    WriteRun(dir_.File("a"), testing::EvalFixture::kFrames, 2.0f / 64, true);
    WriteRun(dir_.File("b"), testing::EvalFixture::kFrames, 4.0f / 64, false);
    options_.data_path = dir_.File("world");
    options_.filenames_file = dir_.File("world/eigen_test_files.txt");
    options_.run_a = dir_.File("a");
    options_.run_b = dir_.File("b");
    options_.frames = {0, 2};
    options_.tile_width = 128;
  }

  testing::KittiTempDir dir_;
  ConfidenceFigureOptions options_;
};

cv::Vec3b At(const ConfidenceFigure& fig, int row, int column, int y, int x) {
  const cv::Rect t = fig.Tile(row, column);
  return fig.picture.at<cv::Vec3b>(t.y + y, t.x + x);
}

cv::Vec3b Turbo(int level) {
  cv::Mat grey(1, 1, CV_8UC1, cv::Scalar(level)), colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  return colour.at<cv::Vec3b>(0, 0);
}

TEST_F(ConfidenceFigureTest, SizeIsHeaderRowsOfSevenTilesAndLegend) {
  const ConfidenceFigure fig = DrawConfidenceFigure(options_);
  EXPECT_EQ(fig.tile_width, 128);
  EXPECT_EQ(fig.tile_height, 48);  // 128 x 24 / 64
  EXPECT_EQ(fig.picture.cols, 7 * 128);
  EXPECT_EQ(fig.picture.rows, kFigureHeaderHeight + 2 * 48 + kFigureLegendHeight);
  EXPECT_EQ(fig.picture.type(), CV_8UC3);
  ASSERT_EQ(fig.rows.size(), 2u);
  EXPECT_EQ(fig.rows[1].frame, 2);
}

TEST_F(ConfidenceFigureTest, DepthColumnsShareTheRowRangeAndGtComesFromFocalBaseline) {
  const ConfidenceFigure fig = DrawConfidenceFigure(options_);
  EXPECT_DOUBLE_EQ(fig.rows[0].max_disparity, 4.0);  // run B: 4/64 x 64 px
  // Wall (tile rows 16..47): GT 16 / 8 m = 2 px = run A's 2 px, half the range: turbo(128).
  for (int x : {20, 64, 108}) {
    EXPECT_EQ(At(fig, 0, 1, 40, x), Turbo(128)) << x;
    EXPECT_EQ(At(fig, 0, 2, 40, x), Turbo(128)) << x;
    EXPECT_EQ(At(fig, 0, 3, 40, x), Turbo(255)) << x;
  }
  EXPECT_EQ(At(fig, 1, 1, 8, 100), cv::Vec3b(0, 0, 0));  // sky: no GT
  EXPECT_EQ(At(fig, 1, 2, 8, 100), Turbo(128));           // run A predicts 2 px there too
}

TEST_F(ConfidenceFigureTest, LossIsOneMinusPmConfidenceOnTheRedYellowBar) {
  const ConfidenceFigure fig = DrawConfidenceFigure(options_);
  // L_PM = 1 - 0.25 = 0.75: BGR (0, round(191.25), 255); 1 - 0.6 = 0.4: (0, 102, 255).
  EXPECT_EQ(At(fig, 0, 4, 30, 20), cv::Vec3b(0, 191, 255));
  EXPECT_EQ(At(fig, 0, 4, 30, 108), cv::Vec3b(0, 102, 255));
}

TEST_F(ConfidenceFigureTest, ConfidenceIsYellowAtOneRedAtZeroAndOverlayBlendsItWithTheInput) {
  const ConfidenceFigure fig = DrawConfidenceFigure(options_);
  EXPECT_EQ(At(fig, 1, 5, 30, 20), cv::Vec3b(0, 255, 255));
  EXPECT_EQ(At(fig, 1, 5, 30, 108), cv::Vec3b(0, 0, 255));
  for (int x : {20, 108}) {
    const cv::Vec3b input = At(fig, 1, 0, 30, x), conf = At(fig, 1, 5, 30, x), overlay = At(fig, 1, 6, 30, x);
    EXPECT_EQ(input[0], input[1]);  // the fixture's images are grey
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(overlay[c], 0.5 * input[c] + 0.5 * conf[c], 1.0) << x << " " << c;
  }
  // The input column is the picture, not a constant: its pattern (7x + 13y) mod 256 varies.
  cv::Scalar mean, sd;
  cv::meanStdDev(fig.picture(fig.Tile(0, 0)), mean, sd);
  EXPECT_GT(sd[0], 20.0);
}

TEST_F(ConfidenceFigureTest, BadInputsNameWhatIsWrong) {
  ConfidenceFigureOptions o = options_;
  o.frames = {0, 3};
  const std::string range = ErrorOf([&] { DrawConfidenceFigure(o); });
  EXPECT_NE(range.find("--frames: index 3 is out of range"), std::string::npos) << range;
  EXPECT_NE(range.find("eigen_test_files.txt' has 3 entries"), std::string::npos) << range;
  EXPECT_THROW(DrawConfidenceFigure(o), InputError);

  WriteRun(dir_.File("b2"), 2, 4.0f / 64, false);
  o = options_;
  o.run_b = dir_.File("b2");
  const std::string count = ErrorOf([&] { DrawConfidenceFigure(o); });
  EXPECT_NE(count.find("b2/disparities.npy' holds 2 images"), std::string::npos) << count;

  std::filesystem::remove(dir_.File("a/pm_confidences.npy"));
  const std::string missing = ErrorOf([&] { DrawConfidenceFigure(options_); });
  EXPECT_NE(missing.find("a/pm_confidences.npy' does not exist"), std::string::npos) << missing;
}

TEST_F(ConfidenceFigureTest, MissingGroundTruthIsAnError) {
  std::filesystem::remove(dir_.File("world/2011_09_26/2011_09_26_drive_0001_sync/proj_depth/groundtruth/image_02/0000000002.png"));
  const std::string e = ErrorOf([&] { DrawConfidenceFigure(options_); });
  EXPECT_NE(e.find("GT depth '"), std::string::npos) << e;
  EXPECT_NE(e.find("0000000002.png' does not exist"), std::string::npos) << e;
}

TEST(DefaultFigureFrames, SpreadEvenlyOverTheList) {
  EXPECT_EQ(DefaultFigureFrames(200, 4), (std::vector<int>{0, 50, 100, 150}));
  EXPECT_EQ(DefaultFigureFrames(10, 3), (std::vector<int>{0, 3, 6}));
  EXPECT_EQ(DefaultFigureFrames(3, 4), (std::vector<int>{0, 1, 2}));
  EXPECT_THROW(DefaultFigureFrames(0, 4), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth
