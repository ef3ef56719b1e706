#ifndef ZDEPTH_SRC_LANDSCAPE_DISPARITY_SWEEP_H_
#define ZDEPTH_SRC_LANDSCAPE_DISPARITY_SWEEP_H_

// The uniform disparity grid a loss curve is sampled on: d_i = d_min + i * step,
// i = 0 .. count - 1, with d_{count-1} <= d_max (the last step that fits).

#include <algorithm>
#include <cmath>
#include <sstream>

#include "src/io/stereo_pair.h"

namespace zdepth {

struct DisparitySweep {
  double d_min = 0.0;
  double step = 1.0;
  int count = 0;

  double at(int i) const { return d_min + i * step; }
  double d_last() const { return at(count - 1); }
  bool contains(double d) const { return d >= d_min && d <= d_last(); }
  // The grid sample nearest d (clamped into the grid).
  int NearestIndex(double d) const {
    const long i = std::lround((d - d_min) / step);
    return static_cast<int>(std::clamp<long>(i, 0, count - 1));
  }
};

// Throws InputError unless the numbers are finite, step > 0 and the range holds at least
// 3 samples (the fewest that can show an interior minimum).
inline DisparitySweep MakeSweep(double d_min, double d_max, double step) {
  std::ostringstream msg;
  if (!std::isfinite(d_min) || !std::isfinite(d_max) || !std::isfinite(step)) {
    msg << "disparity range [" << d_min << ", " << d_max << "] step " << step << " is not finite";
    throw InputError(msg.str());
  }
  if (!(step > 0.0)) {
    msg << "disparity step " << step << " must be positive";
    throw InputError(msg.str());
  }
  // The small slack keeps d_max itself on the grid despite rounding (0.1 * 30 < 3).
  const double span = (d_max - d_min) / step;
  if (!(span >= 2.0 - 1e-9)) {
    msg << "empty disparity range [" << d_min << ", " << d_max << "] at step " << step
        << ": need d_max >= d_min + 2 * step";
    throw InputError(msg.str());
  }
  if (span > 1e6) {
    msg << "disparity range [" << d_min << ", " << d_max << "] at step " << step
        << " has more than a million samples";
    throw InputError(msg.str());
  }
  return DisparitySweep{d_min, step, static_cast<int>(std::floor(span + 1e-9)) + 1};
}

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LANDSCAPE_DISPARITY_SWEEP_H_
