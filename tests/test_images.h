#ifndef ZDEPTH_TESTS_TEST_IMAGES_H_
#define ZDEPTH_TESTS_TEST_IMAGES_H_

// Synthetic images made inside the tests, so that expected values follow from how the
// images were built and not from the code under test.

#include <cmath>
#include <random>
#include <string>

#include "src/image/image.h"

namespace zdepth::testing {

inline std::string SourcePath(const std::string& relative) {
  return std::string(ZDEPTH_SOURCE_DIR) + "/" + relative;
}

// Smooth random texture in [0.1, 0.9]: a sum of random sinusoids.
inline Image TexturedImage(int width, int height, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> freq(0.15, 1.3), phase(0.0, 6.283), amp(0.3, 1.0);
  Image image(width, height, channels);
  for (int c = 0; c < channels; ++c) {
    double fx[6], fy[6], ph[6], a[6], total = 0.0;
    for (int k = 0; k < 6; ++k) {
      fx[k] = freq(rng);
      fy[k] = freq(rng) * 0.7;
      ph[k] = phase(rng);
      a[k] = amp(rng);
      total += a[k];
    }
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        double v = 0.0;
        for (int k = 0; k < 6; ++k) v += a[k] * std::sin(fx[k] * x + fy[k] * y + ph[k]);
        image.at(c, y, x) = static_cast<float>(0.5 + 0.4 * v / total);
      }
  }
  return image;
}

// The image translated right by an integer disparity: out(x, y) = in(x - d, y) for the
// right view of a pair whose true left disparity is d everywhere (x_r = x_l - d),
// i.e. right(x) = left(x + d); columns beyond the left image's edge repeat it.
inline Image ShiftLeftByDisparity(const Image& left, int d) {
  Image right(left.width, left.height, left.channels);
  for (int c = 0; c < left.channels; ++c)
    for (int y = 0; y < left.height; ++y)
      for (int x = 0; x < left.width; ++x)
        right.at(c, y, x) = left.at(c, y, std::min(x + d, left.width - 1));
  return right;
}

// A grey image with four vertical bands that exercise the gradient checks: smooth
// texture, near-flat (variance ~ the ZNCC epsilon), exactly flat, and high-contrast
// random binary blocks.
inline Image StressImage(int width, int height, unsigned seed) {
  Image image = TexturedImage(width, height, 1, seed);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  std::bernoulli_distribution bit(0.5);
  const int band = width / 4;
  for (int y = 0; y < height; ++y) {
    for (int x = band; x < 2 * band; ++x) image.at(0, y, x) = static_cast<float>(0.4 + 2e-3 * noise(rng));
    for (int x = 2 * band; x < 3 * band; ++x) image.at(0, y, x) = 0.6f;
  }
  for (int y = 0; y < height; y += 3)
    for (int x = 3 * band; x < width; x += 2) {
      const float v = bit(rng) ? 1.0f : 0.0f;
      for (int j = y; j < std::min(y + 3, height); ++j)
        for (int i = x; i < std::min(x + 2, width); ++i) image.at(0, j, i) = v;
    }
  return image;
}

}  // namespace zdepth::testing

#endif  // ZDEPTH_TESTS_TEST_IMAGES_H_
