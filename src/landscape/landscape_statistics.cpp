#include "src/landscape/landscape_statistics.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "src/landscape/curve_shape.h"

namespace zdepth {

std::vector<PixelSite> CandidatePixels(const Image& gt, int border, const DisparitySweep& sweep) {
  std::vector<PixelSite> sites;
  for (int y = border; y < gt.height - border; ++y)
    for (int x = border; x < gt.width - border; ++x) {
      const double d = gt.at(0, y, x);
      if (d > 0.0 && std::isfinite(d) && sweep.contains(d)) sites.push_back({x, y, d});
    }
  return sites;
}

std::vector<PixelSite> DrawPixels(std::vector<PixelSite> candidates, int n, uint32_t seed) {
  if (n < 3) throw InputError("--pixels " + std::to_string(n) + " must be at least 3 (one per texture class)");
  if (static_cast<size_t>(n) > candidates.size()) {
    throw InputError("--pixels " + std::to_string(n) + " exceeds the " + std::to_string(candidates.size()) +
                     " pixels with known GT inside the sweep and away from the border");
  }
  std::mt19937 rng(seed);
  for (size_t i = 0; i < static_cast<size_t>(n); ++i) {
    const size_t j = i + static_cast<size_t>(rng()) % (candidates.size() - i);
    std::swap(candidates[i], candidates[j]);
  }
  candidates.resize(n);
  return candidates;
}

CurveShape AnalyseCurve(const std::vector<double>& f, const DisparitySweep& sweep, double gt) {
  CurveShape s;
  s.argmin_d = sweep.at(ArgMin(f));
  s.argmin_error = std::abs(s.argmin_d - gt);
  const std::vector<Basin> basins = FindBasins(f);
  s.local_minima = static_cast<int>(basins.size());
  s.basin_width = BasinWidthAt(f, sweep.NearestIndex(gt), sweep.step);
  const double range = *std::max_element(f.begin(), f.end()) - *std::min_element(f.begin(), f.end());
  for (const Basin& b : basins) {
    s.prominent_minima += Prominence(f, b) >= kProminentFraction * range;
    const double d = sweep.at(b.minimum);
    s.integer_minima += std::abs(d - std::round(d)) < 1e-9;
  }
  return s;
}

std::vector<PixelRecord> AnalyseSites(const LandscapeImages& images, const Image& gt,
                                      const std::vector<PixelSite>& sites, const DisparitySweep& sweep,
                                      const NeighbourhoodOptions& options,
                                      const std::function<void(int, int)>& progress) {
  const Image gradient = GradientMagnitude(*images.left_grey[0]);
  const int n = static_cast<int>(sites.size());
  std::vector<PixelRecord> records(n);
  int done = 0;
#pragma omp parallel for schedule(dynamic, 4)
  for (int i = 0; i < n; ++i) {
    PixelRecord& r = records[i];
    r.site = sites[i];
    r.texture = WindowMean(gradient, r.site.x, r.site.y, options.texture_window);
    r.gt_range = GtRangeInWindow(gt, r.site.x, r.site.y, options.edge_window);
    const LossCurves curves = EvaluateCurves(images, r.site.x, r.site.y, sweep);
    for (int l = 0; l < kNumLosses; ++l) r.shape[l] = AnalyseCurve(curves[l], sweep, r.site.gt);
#pragma omp critical(landscape_progress)
    {
      ++done;
      if (progress) progress(done, n);
    }
  }
  std::vector<double> texture(n);
  for (int i = 0; i < n; ++i) texture[i] = records[i].texture;
  const std::vector<TextureClass> classes = TertileClasses(texture);
  for (int i = 0; i < n; ++i) records[i].texture_class = classes[i];
  return records;
}

ShapeSummary Summarise(const std::vector<PixelRecord>& records, int loss,
                       const std::function<bool(const PixelRecord&)>& keep) {
  ShapeSummary s;
  double minima_sq = 0.0, basin_sq = 0.0;
  for (const PixelRecord& r : records) {
    if (!keep(r)) continue;
    const CurveShape& c = r.shape[loss];
    ++s.pixels;
    s.argmin_within_1px += c.argmin_error <= 1.0;
    s.argmin_within_2px += c.argmin_error <= 2.0;
    s.mean_local_minima += c.local_minima;
    s.basin_width_px += c.basin_width;
    minima_sq += static_cast<double>(c.local_minima) * c.local_minima;
    basin_sq += c.basin_width * c.basin_width;
    s.mean_prominent_minima += c.prominent_minima;
    s.integer_minima_share += c.integer_minima;
  }
  if (s.mean_local_minima > 0) s.integer_minima_share /= s.mean_local_minima;
  if (s.pixels > 0) {
    s.argmin_within_1px /= s.pixels;
    s.argmin_within_2px /= s.pixels;
    s.mean_local_minima /= s.pixels;
    s.basin_width_px /= s.pixels;
    s.mean_prominent_minima /= s.pixels;
    const double n = s.pixels;
    // Sample variance from the sums, (sum x^2 - n mean^2) / (n - 1).
    const auto standard_error = [n](double mean, double sum_sq) {
      return n > 1 ? std::sqrt(std::max(sum_sq - n * mean * mean, 0.0) / (n - 1) / n) : 0.0;
    };
    s.se_within_1px = std::sqrt(s.argmin_within_1px * (1.0 - s.argmin_within_1px) / n);
    s.se_local_minima = standard_error(s.mean_local_minima, minima_sq);
    s.se_basin_width = standard_error(s.basin_width_px, basin_sq);
  }
  return s;
}

}  // namespace zdepth
