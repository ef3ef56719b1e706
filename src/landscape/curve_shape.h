#ifndef ZDEPTH_SRC_LANDSCAPE_CURVE_SHAPE_H_
#define ZDEPTH_SRC_LANDSCAPE_CURVE_SHAPE_H_

// Shape of a loss curve f_0 .. f_{n-1} sampled on a uniform disparity grid: the figures
// the loss-landscape experiment uses to test the paper's claim (Fig. "l1_zncc") that the
// patch-based ZNCC loss is smoother, with fewer local minima, than the pixel-wise L1 loss.
//
// Definitions (docs/landscape.md, section "Definitions", repeats them):
//
// * Flat step: consecutive samples with |f_{i+1} - f_i| <= kFlatTolerance. A plateau is a
//   maximal run of samples joined by flat steps; it is one "level" of the curve. The
//   tolerance (1e-9, in loss units; every loss here lies in [0, 1]) absorbs the ~1e-11
//   rounding jitter of a ZNCC over a texture-less patch, which would otherwise turn a
//   constant curve into a comb of spurious minima.
// * Levels: the curve with every plateau collapsed to one level, v_0 .. v_{m-1}; any two
//   consecutive levels differ by more than the tolerance.
// * Strict local minimum: an interior level j (0 < j < m-1) with v_{j-1} > v_j < v_{j+1}.
//   A plateau therefore counts once, and the two ends of the sweep never count: the sweep
//   range is an arbitrary window, and a curve still falling at its end has no minimum
//   inside it. A monotone or constant curve has 0 strict local minima; the ideal curve
//   has exactly 1.
// * Strict local maximum: the same with both inequalities reversed.
// * Basin of a strict local minimum: the samples from its left bounding level to its
//   right bounding level, where a bounding level is the nearest strict local maximum or
//   end level on that side (between two consecutive bounding levels the curve falls,
//   then rises, so each basin holds exactly one strict minimum). In samples, the basin is
//   [L, R] with L = the last sample of the left bounding level and R = the first sample
//   of the right bounding level; a plateau on a ridge belongs to neither neighbour.
//   Its width is (R - L) * step, the distance from ridge to ridge, truncated by the
//   sweep's ends.
// * GT basin width: the width of the basin whose interior L < g < R holds the GT sample
//   g (the grid sample nearest the GT disparity); 0 if no basin's interior holds it
//   (g on a ridge, or on a stretch falling to or rising from an end of the sweep).
// * Prominence of a strict local minimum: the lower of its two bounding levels' values
//   minus its own value, min(f_L, f_R) - f_min: how far the loss must rise before a
//   descent started in the basin could leave it.
// * Global minimum (argmin): the first sample with the smallest value (a constant curve
//   has its argmin at the start of the sweep).

#include <cstddef>
#include <vector>

namespace zdepth {

constexpr double kFlatTolerance = 1e-9;

// One level of the plateau-collapsed curve: samples [first, last], value f_first.
struct CurveLevel {
  int first = 0;
  int last = 0;
  double value = 0.0;
};

struct Basin {
  int left = 0;    // L: last sample of the left bounding level
  int minimum = 0; // first sample of the minimum's plateau
  int right = 0;   // R: first sample of the right bounding level
};

std::vector<CurveLevel> CollapsePlateaus(const std::vector<double>& f,
                                         double tolerance = kFlatTolerance);

// The strict local minima of f, one Basin each, in increasing order.
std::vector<Basin> FindBasins(const std::vector<double>& f, double tolerance = kFlatTolerance);

int CountStrictLocalMinima(const std::vector<double>& f, double tolerance = kFlatTolerance);

// Width (R - L) * step of the basin whose interior holds sample g; 0 if none does.
double BasinWidthAt(const std::vector<double>& f, int g, double step,
                    double tolerance = kFlatTolerance);

// min(f[b.left], f[b.right]) - f[b.minimum].
double Prominence(const std::vector<double>& f, const Basin& b);

// First index of the smallest value; f must not be empty.
int ArgMin(const std::vector<double>& f);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LANDSCAPE_CURVE_SHAPE_H_
