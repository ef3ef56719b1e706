#ifndef ZDEPTH_SRC_LANDSCAPE_POOLED_LANDSCAPE_H_
#define ZDEPTH_SRC_LANDSCAPE_POOLED_LANDSCAPE_H_

// The landscape statistics of several stereo pairs pooled into one set of pixel records.
//
// Pooling rule: every pair is drawn and analysed exactly as the single-pair statistics
// run would analyse it alone (AnalysePair: the same --pixels, --seed, --border and
// windows), on ONE disparity sweep shared by all pairs (the local-minimum count and the
// basin width depend on the sweep, so a common sweep keeps the pairs' curves alike). The
// texture tertiles are those of each pair's own draw, so "low texture" means the least
// textured third of each image, the meaning it has for a single pair (Aloe); pooled
// tertiles would instead rank the images' contrasts against one another. The pooled
// records are pair 0's records, then pair 1's, ..., each tagged with its pair's index, so
// any count over the pool is the sum of the pairs' counts.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "src/image/image.h"
#include "src/io/stereo_pair.h"
#include "src/landscape/disparity_sweep.h"
#include "src/landscape/landscape_statistics.h"

namespace zdepth {

struct DrawOptions {
  int pixels = 2000;
  uint32_t seed = 1;
  int border = 32;
  NeighbourhoodOptions neighbourhood;
};

// The sweep d_min .. d_max at step; d_max < 0 means the largest known GT disparity + margin.
struct SweepRequest {
  double d_min = 0.0;
  double d_max = -1.0;
  double step = 0.25;
  double margin = 8.0;
};

// Largest finite GT value (0 if none).
double MaxKnownGt(const Image& gt);

// The sweep of the request for GT maps whose largest known disparity is max_gt.
DisparitySweep SweepFor(const SweepRequest& request, double max_gt);

// The single-pair statistics: DrawPixels(CandidatePixels(gt, border, sweep), pixels,
// seed), then AnalyseSites; every record's pair index is `pair`.
std::vector<PixelRecord> AnalysePair(const StereoPair& pair, const LandscapeImages& images,
                                     const DisparitySweep& sweep, const DrawOptions& draw, int pair_index = 0,
                                     const std::function<void(int, int)>& progress = nullptr);

struct NamedPair {
  std::string name;  // for reports (a KITTI id such as 000042_10)
  StereoPairOptions options;
};

struct PooledLandscape {
  DisparitySweep sweep;
  std::vector<PixelRecord> records;   // in pair order, PixelRecord::pair = index into pairs
  std::vector<int> candidates;        // per pair: pixels eligible for the draw
};

// Loads every pair once to check it and find the common sweep (so bad input fails before
// the long evaluation), then loads and analyses them one at a time. progress(pair, done,
// total) reports the pixels of the pair being analysed. Throws InputError naming the file
// for a missing or mismatched pair, and for a pair with fewer candidates than --pixels.
PooledLandscape AnalysePooled(const std::vector<NamedPair>& pairs, const SweepRequest& sweep,
                              const DrawOptions& draw,
                              const std::function<void(int, int, int)>& progress = nullptr);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LANDSCAPE_POOLED_LANDSCAPE_H_
