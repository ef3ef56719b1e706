#include "src/eval/kitti_evaluation.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "src/image/bilinear_resize.h"
#include "src/io/stereo_pair.h"

namespace zdepth {
namespace {

std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void CheckFinite(const Image& map, const std::string& what, const std::string& name) {
  for (int y = 0; y < map.height; ++y) {
    const float* row = map.row(0, y);
    for (int x = 0; x < map.width; ++x) {
      if (!std::isfinite(row[x])) {
        throw InputError(what + " of test image '" + name + "': value " + Short(row[x]) + " at (x " +
                         std::to_string(x) + ", y " + std::to_string(y) + ") is not finite");
      }
    }
  }
}

}  // namespace

Image DisparityInPixels(const Image& prediction, int width, int height) {
  Image d = ResizeBilinear(prediction, width, height);
  const float w = static_cast<float>(width);
  for (float& v : d.data) v *= w;  // float, as the script's float32 array times its width
  return d;
}

void CheckStackFinite(const kitti::NpyFloatStack& stack, const std::string& what, const std::string& path) {
  for (std::size_t i = 0; i < stack.data.size(); ++i) {
    if (std::isfinite(stack.data[i])) continue;
    const std::size_t plane = static_cast<std::size_t>(stack.width) * stack.height;
    const std::size_t n = i / plane, y = (i % plane) / stack.width, x = i % stack.width;
    throw InputError(what + " '" + path + "': image " + std::to_string(n) + " has value " + Short(stack.data[i]) +
                     " at (x " + std::to_string(x) + ", y " + std::to_string(y) + ")");
  }
}

Image PredictedDepth(EvalSplit split, const Image& disparity_px, double focal_baseline, double min_depth,
                     double max_depth) {
  Image depth(disparity_px.width, disparity_px.height, 1);
  for (std::size_t i = 0; i < disparity_px.data.size(); ++i) {
    double p = focal_baseline / disparity_px.data[i];
    if (std::isinf(p) && split != EvalSplit::kKitti) p = 0.0;  // eigen's depth_pred[isinf] = 0
    depth.data[i] = static_cast<float>(ClipDepth(p, min_depth, max_depth));
  }
  return depth;
}

ImageEvaluation EvaluateTestImage(const TestGroundTruth& gt, const Image& prediction, const Image* confidence,
                                  const EvaluationOptions& o, std::size_t index, const std::string& name) {
  CheckFinite(prediction, "predicted disparity", name);
  if (confidence != nullptr) CheckFinite(*confidence, "predicted confidence", name);
  const int w = gt.depth.width, h = gt.depth.height;
  const Image disparity = DisparityInPixels(prediction, w, h);
  const Image depth = PredictedDepth(o.split, disparity, gt.focal_baseline, o.min_depth, o.max_depth);

  std::vector<std::uint8_t> mask;
  if (o.split == EvalSplit::kKitti) {
    mask.resize(gt.disparity.data.size());
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = gt.disparity.data[i] > 0.0f;
  } else {
    mask = DepthEvalMask(gt.depth, o.min_depth, o.max_depth, o.crop);
  }
  std::vector<double> g, p, d_est, d_gt, conf;
  const Image resized_confidence = confidence ? ResizeBilinear(*confidence, w, h) : Image();
  const bool has_d1 = o.split != EvalSplit::kEigen;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    g.push_back(gt.depth.data[i]);
    p.push_back(depth.data[i]);
    if (has_d1) {
      d_est.push_back(disparity.data[i]);
      d_gt.push_back(gt.disparity.data[i]);
    }
    if (confidence) conf.push_back(resized_confidence.data[i]);
  }
  if (g.empty()) {
    throw InputError("test image '" + name + "': no ground-truth pixel inside the evaluation mask (depth in (" +
                     Short(o.min_depth) + ", " + Short(o.max_depth) + "), crop " +
                     CropName(o.crop) + ")");
  }
  ImageEvaluation r;
  r.pixels = g.size();
  r.errors = ComputeDepthErrors(g, p);
  r.has_d1 = has_d1;
  if (has_d1) r.d1_all = D1All(d_est, d_gt, o.d1_rule);
  if (confidence) {
    r.has_confidence = true;
    r.sparsification = EvaluateSparsification(g, p, conf, o.seed + index, o.steps);
    if (has_d1) {
      std::vector<std::uint8_t> outlier(d_gt.size());
      for (std::size_t i = 0; i < outlier.size(); ++i) outlier[i] = IsD1Outlier(d_est[i], d_gt[i], o.d1_rule);
      r.d1_auc = ComputeD1ConfidenceAuc(outlier, conf, o.steps);
    }
  }
  return r;
}

EvaluationSummary SummariseEvaluations(const std::vector<ImageEvaluation>& per_image) {
  if (per_image.empty()) throw std::invalid_argument("SummariseEvaluations: no image");
  EvaluationSummary s;
  s.images = per_image.size();
  std::vector<DepthErrors> errors;
  std::vector<SparsificationResult> sparsification;
  const double n = static_cast<double>(per_image.size());
  s.has_d1 = per_image.front().has_d1;
  s.has_confidence = per_image.front().has_confidence;
  for (const ImageEvaluation& e : per_image) {
    errors.push_back(e.errors);
    s.d1_all += e.d1_all / n;
    if (s.has_confidence) {
      sparsification.push_back(e.sparsification);
      if (s.has_d1) {
        s.d1_auc += e.d1_auc.auc / n;
        s.d1_optimal_auc += e.d1_auc.optimal_auc / n;
        if (s.d1_roc.empty()) {
          s.d1_roc.assign(e.d1_auc.roc.size(), 0.0);
          s.d1_optimal_roc.assign(e.d1_auc.roc.size(), 0.0);
        }
        for (std::size_t k = 0; k < s.d1_roc.size(); ++k) {
          s.d1_roc[k] += e.d1_auc.roc[k] / n;
          s.d1_optimal_roc[k] += e.d1_auc.optimal_roc[k] / n;
        }
      }
    }
  }
  s.errors = MeanDepthErrors(errors);
  if (s.has_confidence) s.sparsification = MeanSparsification(sparsification);
  return s;
}

}  // namespace zdepth
