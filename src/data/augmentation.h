#ifndef ZDEPTH_SRC_DATA_AUGMENTATION_H_
#define ZDEPTH_SRC_DATA_AUGMENTATION_H_

// Training-time augmentation of a stereo pair as Godard et al. (monodepth, which the paper's
// training follows) do it:
//   with p = 0.5 flip both views horizontally and swap them: left' = mirror(right),
//     right' = mirror(left). The result is again a rectified pair with x_r = x_l - d and
//     d >= 0: the new left view's disparity is the mirrored right-view disparity of the
//     original pair (tests/data_augmentation_test.cpp checks this by warping);
//   with p = 0.5 a photometric change with one draw for both views:
//     I' = clip(b * c_k * I^g, 0, 1), gamma g in [0.8, 1.2], brightness b in [0.5, 2.0],
//     colour factor c_k in [0.8, 1.2] per channel k.
// Every number of a draw comes from the generator in a fixed order (flip, colour, g, b,
// c_0, c_1, c_2), whether used or not, and uniforms are built from the raw 64-bit output
// (top 53 bits), so a seed gives the same draws with every standard library.

#include <array>
#include <cstdint>
#include <random>

#include "src/image/image.h"

namespace zdepth {

struct AugmentationOptions {
  double flip_probability = 0.5;
  double colour_probability = 0.5;
  double gamma_min = 0.8, gamma_max = 1.2;
  double brightness_min = 0.5, brightness_max = 2.0;
  double colour_min = 0.8, colour_max = 1.2;
};

struct AugmentationDraw {
  bool flip_swap = false;
  bool colour = false;
  double gamma = 1.0;
  double brightness = 1.0;
  std::array<double, 3> colour_factor{{1.0, 1.0, 1.0}};
};

// Uniform in [0, 1) from the top 53 bits of one 64-bit draw.
double UniformUnit(std::mt19937_64* rng);

AugmentationDraw DrawAugmentation(const AugmentationOptions& options, std::mt19937_64* rng);

// Mirrors every row (x -> W - 1 - x) in place.
void MirrorHorizontally(Image* image);

// left' = mirror(right), right' = mirror(left). The views must have the same size.
void FlipSwap(Image* left, Image* right);

// clip(b * c_k * I^g, 0, 1) per channel k (channel k uses c_{k mod 3}).
void ApplyPhotometric(const AugmentationDraw& draw, Image* image);

// The whole draw on one pair: the flip-swap (if drawn), then the photometric change (if drawn)
// on both views.
void Augment(const AugmentationDraw& draw, Image* left, Image* right);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_DATA_AUGMENTATION_H_
