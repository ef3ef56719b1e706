#ifndef ZDEPTH_TESTS_SYNTHETIC_STEREO_SCENE_H_
#define ZDEPTH_TESTS_SYNTHETIC_STEREO_SCENE_H_

// A rectified pair rendered from a known scene, so that the true disparity of every left
// pixel and its visibility in the right view follow from the construction:
// - a slanted background plane (a ground-like slant: disparity grows with the row,
//   d_bg(y) = near + (far - near) (1 - y / H), constant along a row);
// (disparities given as fractions of the width, rendered in pixels)
// - an occluding fronto-parallel box with a larger disparity d_box over the left-view
//   rectangle [x0, x1) x [y0, y1).
// Each surface carries a texture that is a continuous function of its left-view
// coordinates (a sum of sinusoids over several octaves), so the right view is sampled
// exactly:
//   I_r(x_r, y) = texture of the surface visible at x_r, at u = x_r + d_surface.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "src/image/image.h"

namespace zdepth::testing {

struct SceneTexture {
  struct Wave {
    double fx, fy, phase, amplitude;
  };
  std::vector<std::vector<Wave>> channels;  // [c][k]

  SceneTexture(int num_channels, unsigned seed) {
    std::mt19937 rng(seed);
    // Octaves from periods of ~200 px down to ~5 px, so that every scale of the pyramid
    // keeps texture to match (an area-averaged 1/8 level would lose a fine texture).
    std::uniform_real_distribution<double> jitter(0.8, 1.25), angle(0.0, 3.1416), phase(0.0, 6.283);
    channels.resize(num_channels);
    for (auto& waves : channels)
      for (int k = 0; k < 12; ++k) {
        const double f = 0.03 * std::pow(1.4, k) * jitter(rng), a = angle(rng);
        waves.push_back({f * std::cos(a), f * std::sin(a), phase(rng), std::pow(f, -0.3)});
      }
  }
  double operator()(int c, double u, double v) const {
    double sum = 0.0, total = 0.0;
    for (const Wave& w : channels[c]) {
      sum += w.amplitude * std::sin(w.fx * u + w.fy * v + w.phase);
      total += w.amplitude;
    }
    return 0.5 + 0.4 * sum / total;
  }
};

struct StereoScene {
  Image left, right;
  std::vector<double> disparity;  // (H, W) true left-view disparity, px
  std::vector<std::uint8_t> visible;  // (H, W) 1 where the left pixel is seen by the right view
};

struct SceneLayout {  // disparities as fractions of the width (the network's unit)
  double far = 0.0625, near = 0.172;  // background disparity at the top / bottom row
  double box = 0.234;
  double x0 = 0.35, x1 = 0.6, y0 = 0.25, y1 = 0.7;  // box in the left view, fractions of W, H
};

inline StereoScene SlantedPlaneWithBox(int width, int height, unsigned seed, const SceneLayout& layout = {}) {
  const SceneTexture background(3, seed), box(3, seed + 101);
  const double far = layout.far * width, near = layout.near * width, d_box = layout.box * width;
  const double bx0 = layout.x0 * width, bx1 = layout.x1 * width;
  const int by0 = static_cast<int>(layout.y0 * height), by1 = static_cast<int>(layout.y1 * height);
  StereoScene scene{Image(width, height, 3), Image(width, height, 3), {}, {}};
  scene.disparity.resize(static_cast<std::size_t>(width) * height);
  scene.visible.resize(scene.disparity.size());
  for (int y = 0; y < height; ++y) {
    const double d_bg = near + (far - near) * (1.0 - static_cast<double>(y) / height);
    const bool box_row = y >= by0 && y < by1;
    auto in_box = [&](double u) { return box_row && u >= bx0 && u < bx1; };
    for (int x = 0; x < width; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * width + x;
      const bool on_box = in_box(x);
      const double d = on_box ? d_box : d_bg;
      scene.disparity[k] = d;
      // Seen by the right camera: inside its image, and not hidden behind the box there.
      const double x_right = x - d;
      scene.visible[k] = x_right >= 0.0 && (on_box || !in_box(x_right + d_box));
      for (int c = 0; c < 3; ++c) {
        scene.left.at(c, y, x) = static_cast<float>(on_box ? box(c, x, y) : background(c, x, y));
        const double u_box = x + d_box;
        scene.right.at(c, y, x) =
            static_cast<float>(in_box(u_box) ? box(c, u_box, y) : background(c, x + d_bg, y));
      }
    }
  }
  return scene;
}

}  // namespace zdepth::testing

#endif  // ZDEPTH_TESTS_SYNTHETIC_STEREO_SCENE_H_
