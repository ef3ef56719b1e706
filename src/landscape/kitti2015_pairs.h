#ifndef ZDEPTH_SRC_LANDSCAPE_KITTI2015_PAIRS_H_
#define ZDEPTH_SRC_LANDSCAPE_KITTI2015_PAIRS_H_

// The stereo pairs of a KITTI 2015 training folder, for the pooled landscape statistics:
//   left  <dir>/training/image_2/<id>.png
//   right <dir>/training/image_3/<id>.png
//   GT    <dir>/training/disp_noc_0/<id>.png, uint16 = disparity in px x 256, 0 = unknown
// The ids are the <6 digits>_10.png files of disp_noc_0 in name order (the kitti split of
// src/eval/kitti_test_set.h). A request for n of the M ids takes those at the positions
// floor(i M / n), i = 0 .. n - 1: evenly spaced over the sorted ids, so the subset spans the
// whole folder (neighbouring ids may be neighbouring frames of one drive), and n = M takes
// them all.

#include <string>
#include <vector>

#include "src/landscape/pooled_landscape.h"

namespace zdepth {

constexpr double kKitti2015GtScale = 256.0;

// Positions floor(i * total / n), i = 0 .. n - 1. Throws InputError unless 1 <= n <= total.
std::vector<size_t> EvenlySpacedPositions(size_t total, int n);

struct Kitti2015Selection {
  std::vector<NamedPair> pairs;   // name = the id, e.g. 000042_10
  size_t available = 0;           // ids in the folder
  std::string gt_folder;          // <dir>/training/disp_noc_0
};

// n evenly spaced pairs of kitti2015_dir, loaded at `scale`. Throws InputError naming the
// folder if it has no disp_noc_0 or no id in it, or fewer than n ids; a missing view is
// reported by LoadStereoPair when the pair is loaded.
Kitti2015Selection SelectKitti2015Pairs(const std::string& kitti2015_dir, int n, double scale);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LANDSCAPE_KITTI2015_PAIRS_H_
