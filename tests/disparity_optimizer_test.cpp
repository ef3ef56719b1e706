// The coarse-to-fine Ceres optimiser on a synthetic pair whose disparity is known by
// construction: a textured background plane at 4 px and a textured fronto-parallel
// rectangle at 12 px in front of it. Also the energy's surrogate gradient, which L-BFGS
// follows, against central differences (and a deliberately wrong gradient).

#include "src/optimize/coarse_to_fine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "src/common/gradient_comparison.h"
#include "src/optimize/paper_energy.h"
#include "src/optimize/stereo_levels.h"

namespace zdepth {
namespace {

constexpr int kWidth = 128, kHeight = 96;
constexpr int kBackground = 4, kForeground = 12;
constexpr int kRectX0 = 48, kRectX1 = 96, kRectY0 = 24, kRectY1 = 72;

// Texture at every pyramid scale: random grids of cell size 1, 2, 4, 8 and 16 px,
// bilinearly interpolated and summed, so that each level keeps detail to match.
std::vector<float> MultiScaleTexture(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> out(static_cast<std::size_t>(width) * height, 0.0f);
  for (int cell : {1, 2, 4, 8, 16}) {
    const int gw = width / cell + 2, gh = height / cell + 2;
    std::vector<float> grid(static_cast<std::size_t>(gw) * gh);
    for (float& g : grid) g = u(rng);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const float fx = static_cast<float>(x) / cell, fy = static_cast<float>(y) / cell;
        const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
        const float tx = fx - ix, ty = fy - iy;
        const float top = grid[iy * gw + ix] * (1 - tx) + grid[iy * gw + ix + 1] * tx;
        const float bottom = grid[(iy + 1) * gw + ix] * (1 - tx) + grid[(iy + 1) * gw + ix + 1] * tx;
        out[y * width + x] += 0.08f * (top * (1 - ty) + bottom * ty);
      }
  }
  for (float& v : out) v = std::min(0.95f, std::max(0.05f, 0.5f + v));
  return out;
}

bool InRect(int x, int y) { return x >= kRectX0 && x < kRectX1 && y >= kRectY0 && y < kRectY1; }

struct SyntheticPair {
  Image left, right;
  std::vector<double> disparity;  // true left disparity
  std::vector<bool> visible;      // left pixel seen in the right view
};

// The background texture lives on a canvas wide enough for x_r + 4; the rectangle's on
// the left view's coordinates. Right pixel x_r shows the rectangle where x_r + 12 falls
// in it (the nearer surface wins), else the background at x_r + 4.
SyntheticPair MakePair() {
  const int canvas = kWidth + kBackground;
  const std::vector<float> back = MultiScaleTexture(canvas, kHeight, 11);
  const std::vector<float> front = MultiScaleTexture(kWidth, kHeight, 12);
  SyntheticPair p{Image(kWidth, kHeight, 1), Image(kWidth, kHeight, 1), {}, {}};
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const bool fg = InRect(x, y);
      p.left.at(0, y, x) = fg ? front[y * kWidth + x] : back[y * canvas + x];
      const bool fg_r = InRect(x + kForeground, y);
      p.right.at(0, y, x) = fg_r ? front[y * kWidth + x + kForeground] : back[y * canvas + x + kBackground];
      p.disparity.push_back(fg ? kForeground : kBackground);
      // Hidden: background pixels whose right-view position x - 4 is covered by the
      // rectangle (x - 4 + 12 in [x0, x1), i.e. x in [x0 - 8, x0)); out of view: x < 4.
      const bool hidden = !fg && InRect(x - kBackground + kForeground, y);
      p.visible.push_back(x >= kBackground && !hidden);
    }
  return p;
}

// A pixel whose 5x5 level-0 patch (the ZNCC window) holds only visible pixels of its own
// disparity: there the fronto-parallel patch lies on one surface.
bool PatchOnOneSurface(const SyntheticPair& p, int x, int y) {
  const int i = y * kWidth + x;
  for (int j = -2; j <= 2; ++j)
    for (int k = -2; k <= 2; ++k) {
      const int xn = std::clamp(x + k, 0, kWidth - 1), yn = std::clamp(y + j, 0, kHeight - 1);
      const int n = yn * kWidth + xn;
      if (!p.visible[n] || p.disparity[n] != p.disparity[i]) return false;
    }
  return true;
}

TEST(DisparityOptimizer, RecoversPiecewiseConstantDisparity) {
  const SyntheticPair pair = MakePair();
  DisparityOptimizerOptions options;  // the defaults: paper's weights, patches 5, 5, 7, 9
  options.max_disparity = 20.0;
#if defined(__SANITIZE_ADDRESS__)
  options.solve.max_iterations = 10;  // the sanitised build runs ~20x slower
#endif
  const DisparityOptimizerResult result = OptimizeDisparity(pair.left, pair.right, options);
  ASSERT_EQ(result.fields.width, kWidth);
  ASSERT_EQ(result.levels.size(), 4u);
  int visible = 0, wrong = 0, interior = 0, wrong_interior = 0;
  double worst_interior = 0.0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const int i = y * kWidth + x;
      if (!pair.visible[i]) continue;
      const double e = std::abs(result.fields.left[i] - pair.disparity[i]);
      ++visible;
      wrong += e > 0.5;
      if (!PatchOnOneSurface(pair, x, y)) continue;
      ++interior;
      wrong_interior += e > 0.5;
      worst_interior = std::max(worst_interior, e);
    }
  // Every non-occluded pixel away from depth edges and occlusions, and 99 % of all of
  // them (the rest lie within two pixels of an edge, where the patch straddles surfaces).
  EXPECT_GT(interior, visible * 3 / 4);
  EXPECT_EQ(wrong_interior, 0) << "of " << interior << "; worst error " << worst_interior << " px";
  EXPECT_LE(wrong, visible / 100) << "of " << visible << " non-occluded pixels";
  for (const LevelReport& level : result.levels) {
    EXPECT_TRUE(level.refined);
    EXPECT_LE(level.solve.after.total, level.solve.before.total) << "level " << level.level;
  }
}

// Interior pixels of the rectangle whose 5x5 patch lies on it alone.
std::vector<int> RectangleInterior(const SyntheticPair& pair) {
  std::vector<int> out;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      if (InRect(x, y) && PatchOnOneSurface(pair, x, y)) out.push_back(y * kWidth + x);
  return out;
}

DisparityOptimizerOptions LocalDescentOptions() {
  DisparityOptimizerOptions options;
  options.max_disparity = 20.0;
  options.solve.max_iterations = 100;
#if defined(__SANITIZE_ADDRESS__)
  options.solve.max_iterations = 25;
#endif
  return options;
}

// Worked by hand: d_l = 1 1 1 3 3 1 1 1 carries x = 1..7 to x - d = 0 1 0 1 4 5 6; the 3s
// win at 0 and 1, the background lands on 4, 5, 6; 2 and 3 (uncovered) take min(3, 1) and 7
// (nothing lands right of it) its left neighbour's 1.
TEST(RightFromLeft, CarriesNearestSurfaceAndFillsWithBackground) {
  const std::vector<double> left = {1, 1, 1, 3, 3, 1, 1, 1};
  const std::vector<double> right = RightFromLeft(left, 8, 1);
  EXPECT_EQ(right, (std::vector<double>{3, 3, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(RightFromLeft({9, 9}, 2, 1), (std::vector<double>{0, 0})) << "a row nothing lands on";
}

// From the truth moved by 0.4 px the descent returns to it: within the basin it converges.
TEST(RefineDisparity, ConvergesWithinTheBasin) {
  const SyntheticPair pair = MakePair();
  DisparityFields initial(kWidth, kHeight);
  initial.left = pair.disparity;
  initial.right = RightFromLeft(pair.disparity, kWidth, kHeight);
  for (View v : {View::kLeft, View::kRight})
    for (double& d : initial.of(v)) d += 0.4;
  const DisparityOptimizerResult result = RefineDisparity(pair.left, pair.right, LocalDescentOptions(), initial);
  ASSERT_EQ(result.levels.size(), 1u);
  ASSERT_EQ(result.fields.width, kWidth);
  EXPECT_LT(result.levels[0].solve.after.total, result.levels[0].solve.before.total);
  int interior = 0, wrong = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      if (!PatchOnOneSurface(pair, x, y)) continue;
      const int i = y * kWidth + x;
      ++interior;
      wrong += std::abs(result.fields.left[i] - pair.disparity[i]) > 0.25;
    }
  EXPECT_LE(wrong, interior / 100) << "of " << interior << " interior pixels";
}

// From the background's 4 px everywhere the rectangle at 12 px is 8 px away from every
// pixel's estimate: local descent leaves it near the background (the coarse-to-fine search
// above finds it), which is what a local minimum of Eq. 2 means.
TEST(RefineDisparity, StaysInTheBasinItStartsIn) {
  const SyntheticPair pair = MakePair();
  const DisparityOptimizerResult result =
      RefineDisparity(pair.left, pair.right, LocalDescentOptions(), DisparityFields(kWidth, kHeight, kBackground));
  std::vector<double> rect;
  for (int i : RectangleInterior(pair)) rect.push_back(result.fields.left[i]);
  ASSERT_GT(rect.size(), 500u);
  std::nth_element(rect.begin(), rect.begin() + rect.size() / 2, rect.end());
  EXPECT_LT(rect[rect.size() / 2], 0.5 * (kBackground + kForeground)) << "median rectangle disparity";
  EXPECT_LE(result.levels[0].solve.after.total, result.levels[0].solve.before.total);
}

TEST(RefineDisparity, RejectsEmptyInitialFields) {
  const SyntheticPair pair = MakePair();
  EXPECT_THROW(RefineDisparity(pair.left, pair.right, LocalDescentOptions(), DisparityFields()),
               std::invalid_argument);
}

// d Surrogate / d x against central differences at points whose samples stay off the
// sampler's kinks (fractional disparities in [0.1, 0.9]), for 80 random parameters of both
// views; the same comparison must reject the gradient scaled by 1.01.
TEST(PaperEnergy, SurrogateGradientMatchesCentralDifferences) {
  const SyntheticPair pair = MakePair();
  const std::vector<StereoLevel> levels = BuildStereoLevels(pair.left, pair.right, 3);
  const StereoLevel& level = levels[2];  // 32 x 24
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> frac(0.1, 0.9);
  DisparityFields fields(level.width(), level.height());
  for (View v : {View::kLeft, View::kRight})
    for (double& d : fields.of(v)) d = std::uniform_int_distribution<int>(0, 3)(rng) + frac(rng);
  for (DisparityUnit unit : {DisparityUnit::kWidth, DisparityUnit::kPixel}) {
    PaperEnergy energy(level, 7, LossWeights{}, SurrogateOptions{}, unit, fields);
    std::vector<double> x = FlattenFields(fields), gradient(x.size());
    energy.Surrogate(x.data(), gradient.data());
    std::vector<double> analytic, numeric, wrong;
    const double h = 1e-6;
    for (int probe = 0; probe < 80; ++probe) {
      const std::size_t i = std::uniform_int_distribution<std::size_t>(0, x.size() - 1)(rng);
      const double keep = x[i];
      x[i] = keep + h;
      const double up = energy.Surrogate(x.data(), nullptr);
      x[i] = keep - h;
      const double down = energy.Surrogate(x.data(), nullptr);
      x[i] = keep;
      numeric.push_back((up - down) / (2 * h));
      analytic.push_back(gradient[i]);
      wrong.push_back(1.01 * gradient[i]);
    }
    GradientCheckRow row{"surrogate", 0, 0, 1e-4, 1e-3, 0};
    CompareGradients(analytic.data(), numeric.data(), analytic.size(), &row);
    EXPECT_TRUE(row.passed()) << "max relative error " << row.max_rel_error;
    GradientCheckRow off{"surrogate x 1.01", 0, 0, 1e-4, 1e-3, 0};
    CompareGradients(wrong.data(), numeric.data(), wrong.size(), &off);
    EXPECT_FALSE(off.passed());
  }
}

}  // namespace
}  // namespace zdepth
