#ifndef ZDEPTH_SRC_LANDSCAPE_LANDSCAPE_STATISTICS_H_
#define ZDEPTH_SRC_LANDSCAPE_LANDSCAPE_STATISTICS_H_

// Statistics of the loss curves over many pixels with known GT disparity: how often each
// loss's global minimum lies at the GT disparity, how many strict local minima its curve
// has, and how wide the basin around the GT disparity is (definitions in curve_shape.h).

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "src/image/image.h"
#include "src/landscape/disparity_sweep.h"
#include "src/landscape/loss_curves.h"
#include "src/landscape/neighbourhood.h"

namespace zdepth {

struct PixelSite {
  int x = 0;
  int y = 0;
  double gt = 0.0;  // GT disparity at the loaded scale
};

// Pixels with a known GT disparity inside the sweep and at least `border` pixels from
// every image edge, in row-major order.
std::vector<PixelSite> CandidatePixels(const Image& gt, int border, const DisparitySweep& sweep);

// n distinct candidates, drawn by a partial Fisher-Yates shuffle driven by the raw
// std::mt19937 stream (index i + rng() % (size - i)), so the draw is the same with every
// standard library. Throws InputError if there are fewer than n candidates or n < 3.
std::vector<PixelSite> DrawPixels(std::vector<PixelSite> candidates, int n, uint32_t seed);

// Diagnostics beyond the figures (summary.md only): a prominent minimum has
// Prominence >= kProminentFraction * (max f - min f), a scale-free notion of a minimum
// deep enough to matter; an integer minimum sits at an integer disparity, a kink of the
// linear interpolation between pixel columns.
constexpr double kProminentFraction = 0.1;

struct CurveShape {
  double argmin_d = 0.0;       // disparity of the global minimum (ArgMin)
  double argmin_error = 0.0;   // |argmin_d - GT|
  int local_minima = 0;        // CountStrictLocalMinima
  double basin_width = 0.0;    // BasinWidthAt the GT sample, px
  int prominent_minima = 0;    // strict local minima with the prominence above
  int integer_minima = 0;      // strict local minima at an integer disparity
};

CurveShape AnalyseCurve(const std::vector<double>& f, const DisparitySweep& sweep, double gt);

struct PixelRecord {
  PixelSite site;
  double texture = 0.0;   // WindowMean of the left view's GradientMagnitude
  double gt_range = 0.0;  // GtRangeInWindow
  TextureClass texture_class = kLowTexture;
  std::array<CurveShape, kNumLosses> shape;
  int pair = 0;           // index of the stereo pair in a pooled run (pooled_landscape.h)
};

struct NeighbourhoodOptions {
  int texture_window = 9;  // odd
  int edge_window = 11;    // odd
};

// Evaluates every loss curve of every site (OpenMP over sites) and analyses it; the
// texture classes are the rank tertiles of the sites' texture. progress(done, total) is
// called from one thread at a time.
std::vector<PixelRecord> AnalyseSites(const LandscapeImages& images, const Image& gt,
                                      const std::vector<PixelSite>& sites, const DisparitySweep& sweep,
                                      const NeighbourhoodOptions& options,
                                      const std::function<void(int, int)>& progress = nullptr);

// The figures for one loss over a set of pixels.
struct ShapeSummary {
  int pixels = 0;
  double argmin_within_1px = 0.0;  // fraction with argmin_error <= 1
  double argmin_within_2px = 0.0;  // fraction with argmin_error <= 2
  double mean_local_minima = 0.0;
  double basin_width_px = 0.0;     // mean GT basin width (0s included)
  double mean_prominent_minima = 0.0;
  double integer_minima_share = 0.0;  // integer minima / all strict minima, pooled
  // Standard errors over the pixels: sqrt(p (1 - p) / n) for the fraction, sample
  // standard deviation / sqrt(n) for the means.
  double se_within_1px = 0.0;
  double se_local_minima = 0.0;
  double se_basin_width = 0.0;
};

// Summary of loss `loss` over the records for which keep(record) holds.
ShapeSummary Summarise(const std::vector<PixelRecord>& records, int loss,
                       const std::function<bool(const PixelRecord&)>& keep);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LANDSCAPE_LANDSCAPE_STATISTICS_H_
