#include "src/landscape/curve_shape.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace zdepth {

std::vector<CurveLevel> CollapsePlateaus(const std::vector<double>& f, double tolerance) {
  std::vector<CurveLevel> levels;
  for (int i = 0; i < static_cast<int>(f.size()); ++i) {
    if (!levels.empty() && std::abs(f[i] - f[i - 1]) <= tolerance) {
      levels.back().last = i;
    } else {
      levels.push_back({i, i, f[i]});
    }
  }
  return levels;
}

std::vector<Basin> FindBasins(const std::vector<double>& f, double tolerance) {
  const std::vector<CurveLevel> v = CollapsePlateaus(f, tolerance);
  const int m = static_cast<int>(v.size());
  std::vector<Basin> basins;
  // Levels alternate falling and rising stretches; a bounding level is a strict local
  // maximum or an end level. Walk them once, remembering the last bounding level.
  int left_bound = 0;
  for (int j = 1; j + 1 < m; ++j) {
    const bool is_min = v[j - 1].value > v[j].value && v[j].value < v[j + 1].value;
    const bool is_max = v[j - 1].value < v[j].value && v[j].value > v[j + 1].value;
    if (is_max) left_bound = j;
    if (!is_min) continue;
    int right_bound = j + 1;
    while (right_bound + 1 < m && v[right_bound + 1].value > v[right_bound].value) ++right_bound;
    basins.push_back({v[left_bound].last, v[j].first, v[right_bound].first});
  }
  return basins;
}

int CountStrictLocalMinima(const std::vector<double>& f, double tolerance) {
  return static_cast<int>(FindBasins(f, tolerance).size());
}

double BasinWidthAt(const std::vector<double>& f, int g, double step, double tolerance) {
  for (const Basin& b : FindBasins(f, tolerance)) {
    if (b.left < g && g < b.right) return (b.right - b.left) * step;
  }
  return 0.0;
}

double Prominence(const std::vector<double>& f, const Basin& b) {
  return std::min(f[b.left], f[b.right]) - f[b.minimum];
}

int ArgMin(const std::vector<double>& f) {
  assert(!f.empty());
  int best = 0;
  for (int i = 1; i < static_cast<int>(f.size()); ++i) {
    if (f[i] < f[best]) best = i;
  }
  return best;
}

}  // namespace zdepth
