#include "src/landscape/loss_curves.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "src/io/stereo_pair.h"

namespace zdepth {
namespace {

std::vector<std::shared_ptr<const Image>> GreyPyramid(const Image& image) {
  std::vector<std::shared_ptr<const Image>> levels;
  for (Image& level : BuildPyramid(ToGrey(image), kPyramidLevels)) {
    levels.push_back(std::make_shared<const Image>(std::move(level)));
  }
  return levels;
}

int MapCoordinate(int v, int size0, int size_k) {
  const int mapped = static_cast<int>(std::floor((v + 0.5) * size_k / size0));
  return std::min(mapped, size_k - 1);
}

// The functors read their constant pixel at construction, so check before building any.
const Image& LeftViewAt(const LandscapeImages& images, int x, int y) {
  CheckPixelInside(x, y, images.width(), images.height());
  return *images.left;
}

}  // namespace

void CheckPixelInside(int x, int y, int width, int height) {
  if (x < 0 || x >= width || y < 0 || y >= height) {
    throw InputError("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                     ") is outside the " + std::to_string(width) + "x" + std::to_string(height) +
                     " image");
  }
}

LandscapeImages LandscapeImages::FromPair(const Image& left, const Image& right) {
  if (left.width != right.width || left.height != right.height || left.channels != right.channels) {
    throw InputError("left and right views differ in size or channels");
  }
  // The coarsest level must still hold the largest multi-scale patch.
  const int min_size = (1 << (kPyramidLevels - 1)) * kMultiScalePatchSizes.back();
  if (left.width < min_size || left.height < min_size) {
    throw InputError("views of " + std::to_string(left.width) + "x" + std::to_string(left.height) +
                     " are too small for the multi-scale loss (need at least " +
                     std::to_string(min_size) + "x" + std::to_string(min_size) + ")");
  }
  LandscapeImages images;
  images.left = std::make_shared<const Image>(left);
  images.right = std::make_shared<const Image>(right);
  images.left_grey = GreyPyramid(left);
  images.right_grey = GreyPyramid(right);
  return images;
}

LevelPixel MapToLevel(int x, int y, const Image& level0, const Image& level_k) {
  return {MapCoordinate(x, level0.width, level_k.width), MapCoordinate(y, level0.height, level_k.height),
          DisparityScale(level0.width, level_k.width)};
}

PixelLosses::PixelLosses(const LandscapeImages& images, int x, int y)
    : l1_(LeftViewAt(images, x, y), images.right, x, y) {
  for (int n : kSinglePatchSizes) single_.emplace_back(images.left_grey[0], images.right_grey[0], x, y, n);
  for (int k = 0; k < kPyramidLevels; ++k) {
    const LevelPixel p = MapToLevel(x, y, *images.left_grey[0], *images.left_grey[k]);
    multi_.emplace_back(images.left_grey[k], images.right_grey[k], p.x, p.y, kMultiScalePatchSizes[k]);
    multi_disparity_scale_.push_back(p.disparity_scale);
  }
}

std::array<double, kNumLosses> PixelLosses::Evaluate(double d) const {
  std::array<double, kNumLosses> loss{};
  l1_(&d, &loss[kL1]);
  for (size_t i = 0; i < single_.size(); ++i) single_[i](&d, &loss[kZncc5 + i]);
  double sum = 0.0;
  for (size_t k = 0; k < multi_.size(); ++k) {
    const double d_k = d * multi_disparity_scale_[k];
    double level_loss = 0.0;
    multi_[k](&d_k, &level_loss);
    sum += level_loss;
  }
  loss[kZnccMultiScale] = sum / static_cast<double>(multi_.size());
  return loss;
}

LossCurves EvaluateCurves(const LandscapeImages& images, int x, int y, const DisparitySweep& sweep) {
  const PixelLosses losses(images, x, y);
  LossCurves curves;
  for (auto& c : curves) c.resize(sweep.count);
  for (int i = 0; i < sweep.count; ++i) {
    const std::array<double, kNumLosses> v = losses.Evaluate(sweep.at(i));
    for (int l = 0; l < kNumLosses; ++l) curves[l][i] = v[l];
  }
  return curves;
}

}  // namespace zdepth
