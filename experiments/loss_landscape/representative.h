#ifndef ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_REPRESENTATIVE_H_
#define ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_REPRESENTATIVE_H_

// The three pixels whose curves the statistics run draws, chosen by rule from the drawn
// pixels so that results/ holds the paper's figure without hand-picking:
//   low texture : the median-texture pixel of the low tertile;
//   depth edge  : the median-GT-range pixel of the depth-edge pixels (GT range in the
//                 edge window >= edge_range), or the largest-range pixel if there is none;
//   high texture: the median-texture pixel of the high tertile.
// "Median" = element (k - 1) / 2 of the k candidates sorted by the key, ties in draw order.

#include <string>
#include <vector>

#include "src/landscape/landscape_statistics.h"

namespace zdepth {

struct Representative {
  std::string role;  // "low texture", "depth edge", "high texture"
  size_t record = 0; // index into the records
};

std::vector<Representative> ChooseRepresentatives(const std::vector<PixelRecord>& records, double edge_range);

inline bool IsDepthEdge(const PixelRecord& r, double edge_range) { return r.gt_range >= edge_range; }

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_REPRESENTATIVE_H_
