// The three evaluation splits end to end on the tiny KITTI-layout world of
// tests/eval_kitti_fixture.h (a wall at 8 m, f B = 16, predictions exact on the left half
// and 2 or 6 px on the right half of frames 1 and 2), the prediction resizing, the
// splits' depth conversion, the report formats and the bad-input errors. Expected figures
// are derived by hand from the fixture's construction.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "src/eval/kitti_evaluation.h"
#include "src/eval/kitti_report.h"
#include "src/eval/kitti_test_set.h"
#include "src/image/bilinear_resize.h"
#include "src/io/file_bytes.h"
#include "src/io/stereo_pair.h"
#include "tests/eval_kitti_fixture.h"

namespace zdepth {
namespace {

using testing::EvalFixture;

std::string WorldDir() {
  return (std::filesystem::temp_directory_path() / ("eval_kitti_protocol_" + std::to_string(::getpid()))).string();
}

const EvalFixture& World() {
  static const EvalFixture world = testing::WriteEvalFixture(WorldDir());
  return world;
}

class RemoveWorld : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(WorldDir()); }
};
[[maybe_unused]] ::testing::Environment* const kRemoveWorld = ::testing::AddGlobalTestEnvironment(new RemoveWorld);

TestSetOptions Options(EvalSplit split) {
  TestSetOptions o;
  o.split = split;
  o.gt_path = split == EvalSplit::kKitti ? World().kitti_root() : World().root;
  o.kitti_focal = EvalFixture::kFocal;
  o.kitti_baseline = EvalFixture::kBaseline;
  return o;
}

std::vector<ImageEvaluation> EvaluateAll(EvalSplit split, EvalCrop crop = EvalCrop::kNone, bool confidence = false) {
  const TestSetOptions o = Options(split);
  GroundTruthLoader loader(o);
  EvaluationOptions e;
  e.split = split;
  e.crop = crop;
  std::vector<ImageEvaluation> out;
  const std::vector<TestFrame> frames = ListTestFrames(o);
  const Image conf = testing::FixtureConfidence();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    out.push_back(EvaluateTestImage(loader.Load(frames[i]), testing::FixturePrediction(static_cast<int>(i)),
                                    confidence ? &conf : nullptr, e, i, frames[i].name));
  }
  return out;
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(EvalKittiProtocol, EigenGroundTruthIsTheVelodyneDepthMap) {
  const TestSetOptions o = Options(EvalSplit::kEigen);
  const std::vector<TestFrame> frames = ListTestFrames(o);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].name, "2011_09_26/2011_09_26_drive_0001_sync/image_02/data/0000000002.png");
  GroundTruthLoader loader(o);
  const TestGroundTruth gt = loader.Load(frames[0]);
  EXPECT_EQ(gt.depth.width, 64);  // the image file's size
  EXPECT_EQ(gt.depth.height, 24);
  EXPECT_DOUBLE_EQ(gt.focal_baseline, 16.0);  // P_rect_02(0,0) = 32, baseline 0.5
  EXPECT_FLOAT_EQ(gt.depth.at(0, 8, 0), 8.0f);   // a scan point (even column)
  EXPECT_FLOAT_EQ(gt.depth.at(0, 23, 62), 8.0f);
  EXPECT_EQ(gt.depth.at(0, 8, 1), 0.0f);         // odd columns have no point
  EXPECT_EQ(gt.depth.at(0, 7, 0), 0.0f);         // the sky
  EXPECT_TRUE(gt.disparity.empty());
}

TEST(EvalKittiProtocol, PerImageFiguresByHandOnEverySplit) {
  // Half the evaluated pixels exact, half at p = 16 / d: frame 1 d = 4 px -> p = 4 m,
  // frame 2 d = 6 px -> p = 8/3 m, against g = 8 m (eigen: the 512 scan pixels, even
  // columns, 256 per half; kitti and dense: all 1024 wall pixels).
  //   frame 1: abs_rel 0.5 * 4/8 = 0.25, sq_rel 0.5 * 16/8 = 1, rms sqrt(0.5 * 16) = sqrt 8,
  //            log_rms sqrt(0.5 ln^2 2) = ln 2 / sqrt 2, a1 = a2 = a3 = 0.5 (ratio 2 > 1.25^3);
  //            D1: error 2 px < 3: 0 %
  //   frame 2: abs_rel 0.5 * (16/3)/8 = 1/3, sq_rel 0.5 (16/3)^2 / 8 = 16/9,
  //            rms sqrt(0.5 * 256/9) = 16 / (3 sqrt 2), log_rms ln 3 / sqrt 2, a_k = 0.5;
  //            D1: error 4 px >= 3 and 200 % on half the pixels: 50 %
  for (EvalSplit split : {EvalSplit::kEigen, EvalSplit::kKitti, EvalSplit::kDense}) {
    SCOPED_TRACE(EvalSplitName(split));
    const std::vector<ImageEvaluation> r = EvaluateAll(split);
    ASSERT_EQ(r.size(), 3u);
    EXPECT_EQ(r[0].pixels, split == EvalSplit::kEigen ? 512u : 1024u);
    EXPECT_NEAR(r[0].errors.abs_rel, 0.0, 1e-7);
    EXPECT_DOUBLE_EQ(r[0].errors.a1, 1.0);
    EXPECT_NEAR(r[1].errors.abs_rel, 0.25, 1e-7);
    EXPECT_NEAR(r[1].errors.sq_rel, 1.0, 1e-6);
    EXPECT_NEAR(r[1].errors.rms, std::sqrt(8.0), 1e-6);
    EXPECT_NEAR(r[1].errors.log_rms, std::log(2.0) / std::sqrt(2.0), 1e-6);
    EXPECT_DOUBLE_EQ(r[1].errors.a1, 0.5);
    EXPECT_DOUBLE_EQ(r[1].errors.a3, 0.5);
    EXPECT_NEAR(r[2].errors.abs_rel, 1.0 / 3, 1e-6);
    EXPECT_NEAR(r[2].errors.sq_rel, 16.0 / 9, 1e-5);
    EXPECT_NEAR(r[2].errors.rms, 16.0 / (3 * std::sqrt(2.0)), 1e-5);
    EXPECT_NEAR(r[2].errors.log_rms, std::log(3.0) / std::sqrt(2.0), 1e-6);
    EXPECT_EQ(r[2].has_d1, split != EvalSplit::kEigen);
    if (split != EvalSplit::kEigen) {
      EXPECT_DOUBLE_EQ(r[1].d1_all, 0.0);
      EXPECT_DOUBLE_EQ(r[2].d1_all, 50.0);
    }
    // Every image weighs the same: abs_rel (0 + 1/4 + 1/3) / 3 = 7/36, D1 50/3 %.
    const EvaluationSummary s = SummariseEvaluations(r);
    EXPECT_NEAR(s.errors.abs_rel, 7.0 / 36, 1e-7);
    if (s.has_d1) {
      EXPECT_NEAR(s.d1_all, 50.0 / 3, 1e-9);
    }
  }
}

TEST(EvalKittiProtocol, KittiSplitFromMonodepthsStereoList) {
  // kitti_stereo_2015_test_files.txt lines name training/image_2/<id>_10.<ext>; the GT of
  // each is training/disp_noc_0/<id>_10.png, in list order.
  TestSetOptions o = Options(EvalSplit::kKitti);
  o.filenames_file = World().root + "/kitti_list.txt";
  WriteFileBytes(o.filenames_file, "list",
                 "training/image_2/000002_10.jpg training/image_3/000002_10.jpg\n"
                 "training/image_2/000000_10.jpg training/image_3/000000_10.jpg\n");
  const std::vector<TestFrame> frames = ListTestFrames(o);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].name, "000002_10.png");
  EXPECT_EQ(frames[1].gt_file, World().kitti_root() + "/training/disp_noc_0/000000_10.png");
  WriteFileBytes(o.filenames_file, "list", "training/image_2/000002_11.jpg training/image_3/000002_11.jpg\n");
  EXPECT_NE(Message([&] { ListTestFrames(o); }).find("kitti_list.txt' line 1"), std::string::npos);
  // Without a list: every <6 digits>_10.png of disp_noc_0, in name order.
  EXPECT_EQ(ListTestFrames(Options(EvalSplit::kKitti)).size(), 3u);
}

TEST(EvalKittiProtocol, CropsApplyToEigenAndDenseButNotToKitti) {
  // Garg on 24 x 64: rows [floor(9.79459464), floor(23.80540536)) = [9, 23),
  // columns [floor(2.30065344), floor(61.69934656)) = [2, 61): 14 x 59 = 826 wall pixels;
  // the eigen split keeps the even columns 2..60: 14 x 30 = 420.
  EXPECT_EQ(EvaluateAll(EvalSplit::kDense, EvalCrop::kGarg)[0].pixels, 826u);
  EXPECT_EQ(EvaluateAll(EvalSplit::kEigen, EvalCrop::kGarg)[0].pixels, 420u);
  EXPECT_EQ(EvaluateAll(EvalSplit::kKitti, EvalCrop::kGarg)[0].pixels, 1024u);  // the script ignores it
}

TEST(EvalKittiProtocol, ASeparatingConfidenceHasZeroAuseAndTheOptimalD1Auc) {
  // Confidence 1 on the exact left half, 0 on the wrong right half: it removes exactly the
  // wrong pixels first, in the same two tie groups as every oracle, so AUSE = 0; frame 2's
  // D1 AUC is within eps / n = 0.5 / 1024 of 0.5 + 0.5 ln 0.5.
  const std::vector<ImageEvaluation> r = EvaluateAll(EvalSplit::kKitti, EvalCrop::kNone, true);
  for (const ImageEvaluation& e : r)
    for (const MetricSparsification& m : e.sparsification.metric) EXPECT_EQ(m.ause, 0.0);
  const double closed = 0.5 + 0.5 * std::log(0.5);
  EXPECT_DOUBLE_EQ(r[2].d1_auc.optimal_auc, closed);
  EXPECT_GE(r[2].d1_auc.auc, closed);
  EXPECT_LE(r[2].d1_auc.auc, closed + 0.5 / 1024);
  EXPECT_GT(r[2].sparsification.metric[0].aurg, 0.0);
}

TEST(EvalKittiProtocol, BilinearResizeAlignsPixelCentresLikeCv2) {
  // [0, 1] to 4 wide: source x = (x + 0.5) / 2 - 0.5 = -0.25, 0.25, 0.75, 1.25, clamped to
  // [0, 1]: 0, 0.25, 0.75, 1.
  Image two(2, 1, 1);
  two.data = {0.0f, 1.0f};
  const Image four = ResizeBilinear(two, 4, 1);
  EXPECT_EQ(four.data, (std::vector<float>{0.0f, 0.25f, 0.75f, 1.0f}));
  // A half-resolution constant prediction gives the full-resolution figures.
  const TestSetOptions o = Options(EvalSplit::kDense);
  GroundTruthLoader loader(o);
  const TestGroundTruth gt = loader.Load(ListTestFrames(o)[0]);
  Image half(32, 12, 1, 4.0f / 64);  // 4 px at full width: p = 4 m everywhere
  EvaluationOptions e;
  e.split = EvalSplit::kDense;
  EXPECT_NEAR(EvaluateTestImage(gt, half, nullptr, e, 0, "half").errors.abs_rel, 0.5, 1e-7);
}

TEST(EvalKittiProtocol, InfiniteDepthIsClippedDifferentlyPerSplit) {
  // d = 0 -> f B / d = inf: eigen and dense set it to 0 and clip to min_depth; kitti keeps
  // inf and clips to max_depth. d < 0 -> negative depth -> min_depth. d = 2 -> 8 m.
  Image d(3, 1, 1);
  d.data = {0.0f, -1.0f, 2.0f};
  const Image eigen = PredictedDepth(EvalSplit::kEigen, d, 16.0, 1e-3, 80.0);
  const Image kitti = PredictedDepth(EvalSplit::kKitti, d, 16.0, 1e-3, 80.0);
  EXPECT_FLOAT_EQ(eigen.data[0], 1e-3f);
  EXPECT_FLOAT_EQ(kitti.data[0], 80.0f);
  EXPECT_FLOAT_EQ(eigen.data[1], 1e-3f);
  EXPECT_FLOAT_EQ(kitti.data[1], 1e-3f);
  EXPECT_FLOAT_EQ(eigen.data[2], 8.0f);
  EXPECT_FLOAT_EQ(PredictedDepth(EvalSplit::kDense, d, 16.0, 1e-3, 80.0).data[0], 1e-3f);
}

TEST(EvalKittiProtocol, BadInputNamesTheFile) {
  TestSetOptions o = Options(EvalSplit::kEigen);
  o.filenames_file = World().list_missing_velodyne();
  {
    GroundTruthLoader loader(o);
    const TestFrame frame = ListTestFrames(o)[1];
    EXPECT_NE(Message([&] { loader.Load(frame); }).find("velodyne_points/data/0000000003.bin"), std::string::npos);
  }
  o.filenames_file = World().list_missing_calibration();
  {
    GroundTruthLoader loader(o);
    const TestFrame frame = ListTestFrames(o)[2];
    EXPECT_NE(Message([&] { loader.Load(frame); }).find("2011_09_27/calib_cam_to_cam.txt"), std::string::npos);
  }
  o.filenames_file = World().root + "/no_such_list.txt";
  EXPECT_NE(Message([&] { ListTestFrames(o); }).find("no_such_list.txt"), std::string::npos);

  const TestSetOptions dense = Options(EvalSplit::kDense);
  GroundTruthLoader loader(dense);
  const TestGroundTruth gt = loader.Load(ListTestFrames(dense)[0]);
  EvaluationOptions e;
  e.split = EvalSplit::kDense;
  e.min_depth = 50.0;  // the wall is at 8 m: nothing left
  EXPECT_NE(Message([&] { EvaluateTestImage(gt, testing::FixturePrediction(0), nullptr, e, 0, "frame-0"); })
                .find("test image 'frame-0': no ground-truth pixel inside the evaluation mask"),
            std::string::npos);
  e.min_depth = 1e-3;
  Image nan_prediction = testing::FixturePrediction(0);
  nan_prediction.at(0, 20, 40) = std::nanf("");
  EXPECT_NE(Message([&] { EvaluateTestImage(gt, nan_prediction, nullptr, e, 0, "frame-0"); })
                .find("predicted disparity of test image 'frame-0': value nan at (x 40, y 20)"),
            std::string::npos);

  TestSetOptions kitti = Options(EvalSplit::kKitti);
  kitti.kitti_focal = 0.0;  // the table has no width 64
  GroundTruthLoader kitti_loader(kitti);
  EXPECT_NE(Message([&] { kitti_loader.Load(ListTestFrames(kitti)[0]); }).find("000000_10.png"), std::string::npos);
  EXPECT_THROW(ParseEvalSplit("godard"), InputError);
}

TEST(EvalKittiReport, TableInTheScriptsLayout) {
  // Names right-aligned in 10 characters joined by ", "; abs_rel, sq_rel %10.4f, the rest %10.3f.
  EvaluationSummary s;
  s.errors = {0.1234567, 1.5, 5.4321, 0.25, 0.8766, 0.95, 0.999};
  s.has_d1 = true;
  s.d1_all = 29.6124;
  EXPECT_EQ(FormatResultsTable(s),
            "   abs_rel,     sq_rel,        rms,    log_rms,     d1_all,         a1,         a2,         a3\n"
            "    0.1235,     1.5000,      5.432,      0.250,     29.612,      0.877,      0.950,      0.999\n");
  s.has_d1 = false;
  EXPECT_NE(FormatResultsTable(s).find("       nan,"), std::string::npos);
}

TEST(EvalKittiReport, MetricsJsonKeys) {
  const EvaluationSummary s = SummariseEvaluations(EvaluateAll(EvalSplit::kDense, EvalCrop::kNone, true));
  const std::string text = MetricsJson(EvaluationRun{}, s);
  const nlohmann::json json = nlohmann::json::parse(text);
  for (const char* key : {"split", "images", "abs_rel", "sq_rel", "rms", "log_rms", "a1", "a2", "a3", "d1_all",
                          "confidence", "protocol"}) {
    EXPECT_TRUE(json.contains(key)) << key << "\n" << text;
  }
  for (const char* key : {"abs_rel", "sq_rel", "rms", "log_rms", "a1", "a2", "a3"}) {
    EXPECT_TRUE(json.at(key).is_number()) << key << "\n" << text;
  }
  EXPECT_TRUE(json.at("images").is_number_integer());
  EXPECT_GE(json.at("d1_all").get<double>(), 16.6666);
  EXPECT_LT(json.at("d1_all").get<double>(), 16.6667);
  const nlohmann::json& c = json.at("confidence");
  for (const char* metric : {"abs_rel", "rmse", "a1"}) {
    for (const char* figure : {"ause", "aurg", "aurg_sampled"}) {
      EXPECT_TRUE(c.at(metric).at(figure).is_number()) << metric << "." << figure << "\n" << text;
    }
  }
  EXPECT_EQ(c.at("rmse").at("ause").get<double>(), 0.0);
  EXPECT_TRUE(c.at("d1").at("auc").is_number());
  EXPECT_TRUE(c.at("d1").at("optimal_auc").is_number());
  EXPECT_TRUE(c.at("steps").is_number_integer());
  EXPECT_TRUE(c.at("seed").is_number_integer());
  for (const char* key : {"predicted_disp_path", "predicted_conf_path", "gt_path", "test_list", "min_depth",
                          "max_depth", "crop", "d1_rule", "kitti_focal", "kitti_baseline", "velodyne_depth"}) {
    EXPECT_TRUE(json.at("protocol").contains(key)) << key << "\n" << text;
  }
  const std::string eigen = MetricsJson(EvaluationRun{}, SummariseEvaluations(EvaluateAll(EvalSplit::kEigen)));
  // The text form experiments/evaluate_kitti/synthetic_world_test.sh greps for.
  EXPECT_NE(eigen.find("\"d1_all\": null"), std::string::npos) << eigen;
  EXPECT_TRUE(nlohmann::json::parse(eigen).at("d1_all").is_null());
  EXPECT_FALSE(nlohmann::json::parse(eigen).contains("confidence"));
}

}  // namespace
}  // namespace zdepth
