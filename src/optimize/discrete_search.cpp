#include "src/optimize/discrete_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace zdepth {
namespace {

// Below this many pixels a level is searched on one thread: thread start-up and the
// scheduling of 2 shared cores cost more than the work.
constexpr int kParallelPixels = 20000;

template <typename Candidates>
double BestCandidate(const UnaryCost& cost, const Candidates& candidates) {
  double best = candidates[0], best_cost = std::numeric_limits<double>::infinity();
  for (double d : candidates) {
    const double c = cost(d);
    if (c < best_cost) {
      best_cost = c;
      best = d;
    }
  }
  return best;
}

}  // namespace

void WinnerTakeAll(const StereoLevel& level, int patch_size, const LossWeights& w,
                   double max_disparity, DisparityFields* fields) {
  const int w_px = level.width(), h_px = level.height();
  *fields = DisparityFields(w_px, h_px);
  std::vector<double> all;
  for (int d = 0; d <= static_cast<int>(std::floor(max_disparity)); ++d) all.push_back(d);
  for (View v : {View::kLeft, View::kRight}) {
    std::vector<double>& out = fields->of(v);
#pragma omp parallel for schedule(dynamic, 4) if (w_px * h_px > kParallelPixels)
    for (int y = 0; y < h_px; ++y)
      for (int x = 0; x < w_px; ++x)
        out[fields->index(x, y)] = BestCandidate(UnaryCost(level, v, x, y, patch_size, w), all);
  }
}

namespace {

// One pass of propagation along a line of pixels (a row or a column, in either direction):
// pixel k adopts the disparity of pixel k - 1 of the line where that lowers its U.
struct LinePass {
  int start, stride, length;  // pixel indices start + k * stride, k = 0 .. length - 1
};

void Propagate(const StereoLevel& level, View v, int patch_size, const LossWeights& w,
               const LinePass& line, std::vector<double>* d, std::vector<double>* cost) {
  const int width = level.width();
  for (int k = 1; k < line.length; ++k) {
    const int i = line.start + k * line.stride, prev = i - line.stride;
    if ((*d)[prev] == (*d)[i]) continue;
    const double c = UnaryCost(level, v, i % width, i / width, patch_size, w)((*d)[prev]);
    if (c < (*cost)[i]) {
      (*cost)[i] = c;
      (*d)[i] = (*d)[prev];
    }
  }
}

}  // namespace

void LocalSearch(const StereoLevel& level, int patch_size, const LossWeights& w,
                 double max_disparity, const LocalSearchOptions& options, DisparityFields* fields) {
  const int w_px = level.width(), h_px = level.height();
  const int s = options.spread;
  for (View v : {View::kLeft, View::kRight}) {
    const std::vector<double> start = fields->of(v);
    std::vector<double>& out = fields->of(v);
    std::vector<double> cost(out.size());
#pragma omp parallel for schedule(dynamic, 4) if (w_px * h_px > kParallelPixels)
    for (int y = 0; y < h_px; ++y) {
      std::vector<double> candidates;
      for (int x = 0; x < w_px; ++x) {
        candidates.clear();
        const double u = start[fields->index(x, y)];
        for (int o = -options.radius; o <= options.radius; ++o) candidates.push_back(u + o);
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i) {
            if (i == 0 && j == 0) continue;
            const int xn = std::clamp(x + i * s, 0, w_px - 1), yn = std::clamp(y + j * s, 0, h_px - 1);
            candidates.push_back(start[fields->index(xn, yn)]);
          }
        for (double& c : candidates) c = std::clamp(c, 0.0, max_disparity);
        const UnaryCost unary(level, v, x, y, patch_size, w);
        const double best = BestCandidate(unary, candidates);
        out[fields->index(x, y)] = best;
        cost[fields->index(x, y)] = unary(best);
      }
    }
    for (int sweep = 0; sweep < options.sweeps; ++sweep) {
#pragma omp parallel for schedule(dynamic, 4) if (w_px * h_px > kParallelPixels)
      for (int y = 0; y < h_px; ++y) {
        Propagate(level, v, patch_size, w, {y * w_px, 1, w_px}, &out, &cost);
        Propagate(level, v, patch_size, w, {y * w_px + w_px - 1, -1, w_px}, &out, &cost);
      }
#pragma omp parallel for schedule(dynamic, 4) if (w_px * h_px > kParallelPixels)
      for (int x = 0; x < w_px; ++x) {
        Propagate(level, v, patch_size, w, {x, w_px, h_px}, &out, &cost);
        Propagate(level, v, patch_size, w, {(h_px - 1) * w_px + x, -w_px, h_px}, &out, &cost);
      }
    }
  }
}

}  // namespace zdepth
