#include "src/training/validation.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "src/eval/d1_error.h"
#include "src/eval/depth_metrics.h"
#include "src/image/cv_convert.h"
#include "src/kitti/calibration.h"
#include "src/kitti/file_list.h"
#include "src/kitti/focal_baseline.h"
#include "src/kitti/kitti_png.h"
#include "src/trainer/stereo_batch.h"

namespace zdepth {

namespace {
constexpr double kMinDepth = 1e-3, kMaxDepth = 80.0;
}  // namespace

std::optional<std::vector<DenseGroundTruth>> FindDenseGroundTruth(const StereoDataset& pairs) {
  std::vector<DenseGroundTruth> gt;
  for (int i = 0; i < pairs.size(); ++i) {
    kitti::KittiRawFrame frame;
    try {
      frame = kitti::ParseKittiRawPath(pairs.entry(i).left);
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
    const std::string depth = kitti::ResolveDataPath(pairs.data_path(), kitti::GroundTruthDepthPath(frame, frame.camera));
    const std::string calib = kitti::ResolveDataPath(pairs.data_path(), kitti::CalibrationDir(frame) + "/" +
                                                                            kitti::kCamToCamFileName);
    if (!std::filesystem::is_regular_file(depth) || !std::filesystem::is_regular_file(calib)) return std::nullopt;
    const kitti::FocalBaseline fb = kitti::FocalLengthBaseline(kitti::CalibrationFile::Read(calib), frame.camera);
    gt.push_back({depth, fb.focal * fb.baseline});
  }
  return gt;
}

bool DepthFigures(const Image& disparity_fraction, const Image& depth_gt, double focal_baseline, double* abs_rel,
                  double* d1_all) {
  cv::Mat resized;
  cv::resize(ChannelToMat(disparity_fraction, 0), resized, cv::Size(depth_gt.width, depth_gt.height), 0, 0,
             cv::INTER_LINEAR);
  std::vector<double> z_gt, z, d_gt, d;
  for (int y = 0; y < depth_gt.height; ++y)
    for (int x = 0; x < depth_gt.width; ++x) {
      const double g = depth_gt.at(0, y, x);
      if (!(g > kMinDepth && g < kMaxDepth)) continue;
      const double p = resized.at<float>(y, x) * depth_gt.width;
      z_gt.push_back(g);
      z.push_back(ClipDepth(p > 0.0 ? focal_baseline / p : INFINITY, kMinDepth, kMaxDepth));
      d_gt.push_back(focal_baseline / g);
      d.push_back(p);
    }
  if (z_gt.empty()) return false;
  *abs_rel = ComputeDepthErrors(z_gt, z).abs_rel;
  *d1_all = D1All(d, d_gt, D1Rule::kMonodepth);
  return true;
}

ValidationResult Validate(Trainer* trainer, const StereoDataset& pairs, int batch_size, int width, int height,
                          const std::vector<DenseGroundTruth>* ground_truth) {
  ValidationResult r;
  StereoBatch batch;
  double abs_rel = 0.0, d1 = 0.0;
  int with_gt = 0;
  for (int first = 0; first < pairs.size(); first += batch_size) {
    const int n = std::min(batch_size, pairs.size() - first);
    std::vector<StereoSample> samples;
    for (int i = 0; i < n; ++i) samples.push_back(pairs.Load(first + i, width, height));
    std::vector<const Image*> lefts, rights;
    for (const StereoSample& s : samples) {
      lefts.push_back(&s.left);
      rights.push_back(&s.right);
    }
    batch.Set(lefts, rights);
    const StepReport e = trainer->Evaluate(batch);
    r.total += n * e.depth.total;
    r.pm += n * e.depth.pm;
    r.vr += n * e.depth.vr;
    r.ds += n * e.depth.ds;
    r.dc += n * e.depth.dc;
    r.ssim += n * e.depth.ssim;
    r.conf += n * e.confidence;
    r.pairs += n;
    if (ground_truth == nullptr || e.skipped) continue;
    const std::size_t plane = static_cast<std::size_t>(width) * height;
    for (int i = 0; i < n; ++i) {
      Image disparity(width, height, 1);
      const float* left = trainer->depth_net().disparity(0).data() + static_cast<std::size_t>(i) * 2 * plane;
      std::copy(left, left + plane, disparity.data.begin());
      const DenseGroundTruth& gt = (*ground_truth)[first + i];
      double a = 0.0, b = 0.0;
      if (DepthFigures(disparity, kitti::ReadKittiDepthPng(gt.depth_path), gt.focal_baseline, &a, &b)) {
        abs_rel += a;
        d1 += b;
        ++with_gt;
      }
    }
  }
  for (double* v : {&r.total, &r.pm, &r.vr, &r.ds, &r.dc, &r.ssim, &r.conf}) *v /= std::max(r.pairs, 1);
  if (with_gt > 0) {
    r.abs_rel = abs_rel / with_gt;
    r.d1_all = d1 / with_gt;
  }
  return r;
}

}  // namespace zdepth
