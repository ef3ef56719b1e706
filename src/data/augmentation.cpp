#include "src/data/augmentation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace zdepth {

double UniformUnit(std::mt19937_64* rng) { return static_cast<double>((*rng)() >> 11) * 0x1.0p-53; }

namespace {
double Uniform(std::mt19937_64* rng, double lo, double hi) { return lo + (hi - lo) * UniformUnit(rng); }
}  // namespace

AugmentationDraw DrawAugmentation(const AugmentationOptions& o, std::mt19937_64* rng) {
  AugmentationDraw d;
  d.flip_swap = UniformUnit(rng) < o.flip_probability;
  d.colour = UniformUnit(rng) < o.colour_probability;
  const double gamma = Uniform(rng, o.gamma_min, o.gamma_max);
  const double brightness = Uniform(rng, o.brightness_min, o.brightness_max);
  std::array<double, 3> colour;
  for (double& c : colour) c = Uniform(rng, o.colour_min, o.colour_max);
  if (d.colour) {
    d.gamma = gamma;
    d.brightness = brightness;
    d.colour_factor = colour;
  }
  return d;
}

void MirrorHorizontally(Image* image) {
  for (int c = 0; c < image->channels; ++c)
    for (int y = 0; y < image->height; ++y) std::reverse(image->row(c, y), image->row(c, y) + image->width);
}

void FlipSwap(Image* left, Image* right) {
  if (left->width != right->width || left->height != right->height || left->channels != right->channels)
    throw std::invalid_argument("FlipSwap: the two views differ in size");
  std::swap(*left, *right);
  MirrorHorizontally(left);
  MirrorHorizontally(right);
}

void ApplyPhotometric(const AugmentationDraw& d, Image* image) {
  const std::size_t plane = image->plane_size();
  for (int c = 0; c < image->channels; ++c) {
    const double factor = d.brightness * d.colour_factor[c % 3];
    float* p = image->data.data() + c * plane;
    for (std::size_t i = 0; i < plane; ++i)
      p[i] = static_cast<float>(std::clamp(factor * std::pow(static_cast<double>(p[i]), d.gamma), 0.0, 1.0));
  }
}

void Augment(const AugmentationDraw& draw, Image* left, Image* right) {
  if (draw.flip_swap) FlipSwap(left, right);
  if (draw.colour) {
    ApplyPhotometric(draw, left);
    ApplyPhotometric(draw, right);
  }
}

}  // namespace zdepth
