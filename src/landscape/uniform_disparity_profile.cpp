#include "src/landscape/uniform_disparity_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "src/losses/stereo_loss.h"
#include "src/losses/stereo_pyramid.h"

namespace zdepth {

std::vector<NamedLoss> StudyLosses() {
  NamedLoss zncc{"zncc", {}}, l1{"l1", {}}, ssim_l1{"ssim_l1", {}};
  l1.options.weights.pm = 0.0;
  ssim_l1.options.appearance = AppearanceLoss::kSsimL1;
  return {zncc, l1, ssim_l1};
}

std::vector<float> RightViewDisparity(const std::vector<float>& left, int width, int height,
                                      double pixels_per_unit) {
  if (left.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("RightViewDisparity: field size does not match width x height");
  constexpr float kNone = -1.0f;
  std::vector<float> right(left.size(), kNone);
  for (int y = 0; y < height; ++y) {
    const float* l = left.data() + static_cast<std::size_t>(y) * width;
    float* r = right.data() + static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      const long xr = std::lround(x - l[x] * pixels_per_unit);
      if (xr >= 0 && xr < width) r[xr] = std::max(r[xr], l[x]);
    }
    float next = kNone;  // the nearest landed value to the right
    for (int x = width - 1; x >= 0; --x) {
      if (r[x] != kNone) next = r[x];
      else r[x] = next;
    }
    float previous = kNone;
    for (int x = 0; x < width; ++x) {
      if (r[x] != kNone) previous = r[x];
      else r[x] = previous == kNone ? 0.0f : previous;
    }
  }
  return right;
}

std::array<std::vector<float>, kPyramidLevels> MultiScaleFields(const std::vector<float>& left,
                                                                const std::vector<float>& right, int width,
                                                                int height) {
  auto pyramid_of = [&](const std::vector<float>& field) {
    Image image(width, height, 1);
    image.data = field;
    return BuildPyramid(image, kPyramidLevels);
  };
  const std::vector<Image> l = pyramid_of(left), r = pyramid_of(right);
  std::array<std::vector<float>, kPyramidLevels> fields;
  for (int s = 0; s < kPyramidLevels; ++s) {
    fields[s] = l[s].data;
    fields[s].insert(fields[s].end(), r[s].data.begin(), r[s].data.end());
  }
  return fields;
}

std::vector<UniformDisparityProfile> ProfilePair(const Image& left, const Image& right,
                                                 const std::vector<float>& gt_left, const std::vector<double>& c,
                                                 const std::vector<NamedLoss>& losses) {
  const int w = left.width, h = left.height;
  if (right.width != w || right.height != h || right.channels != left.channels)
    throw std::invalid_argument("ProfilePair: the views differ in size");
  if (gt_left.size() != static_cast<std::size_t>(w) * h)
    throw std::invalid_argument("ProfilePair: the GT field does not match the views");
  if (c.empty()) throw std::invalid_argument("ProfilePair: empty sweep");
  const StereoPyramid pyramid = BuildStereoPyramid(left, right);
  const std::array<float*, kPyramidLevels> no_grad{};
  auto loss_of = [&](const std::array<std::vector<float>, kPyramidLevels>& fields, const StereoLossOptions& o) {
    std::array<const float*, kPyramidLevels> d;
    for (int s = 0; s < kPyramidLevels; ++s) d[s] = fields[s].data();
    return StereoLossForwardBackward<float>(pyramid, d, no_grad, 1.0, o);
  };
  const auto gt_fields = MultiScaleFields(gt_left, RightViewDisparity(gt_left, w, h, w), w, h);
  std::vector<UniformDisparityProfile> profiles(losses.size());
  for (std::size_t k = 0; k < losses.size(); ++k) {
    profiles[k].c = c;
    profiles[k].gt = loss_of(gt_fields, losses[k].options);
  }
  for (double value : c) {
    std::array<std::vector<float>, kPyramidLevels> fields = gt_fields;
    for (auto& field : fields) std::fill(field.begin(), field.end(), static_cast<float>(value));
    for (std::size_t k = 0; k < losses.size(); ++k) profiles[k].uniform.push_back(loss_of(fields, losses[k].options));
  }
  return profiles;
}

std::vector<double> UniformSweep(double c_max, double step) {
  if (!(step > 0.0) || !(c_max >= 0.0)) throw std::invalid_argument("UniformSweep: need step > 0 and c_max >= 0");
  std::vector<double> c;
  for (int i = 0; i * step <= c_max + 0.5 * step; ++i) c.push_back(i * step);
  return c;
}

int DescendFrom(const std::vector<double>& curve, int start) {
  int i = std::clamp(start, 0, static_cast<int>(curve.size()) - 1);
  for (;;) {
    const double here = curve[i];
    const double lower = i > 0 ? curve[i - 1] : here, upper = i + 1 < static_cast<int>(curve.size()) ? curve[i + 1] : here;
    if (lower < here && lower <= upper) --i;
    else if (upper < here) ++i;
    else return i;
  }
}

}  // namespace zdepth
