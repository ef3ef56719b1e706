#ifndef ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_CURVE_REPORT_H_
#define ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_CURVE_REPORT_H_

// One pixel's loss curves as files: curve_<x>_<y>.csv (column d, then one column per
// loss) and curve_<x>_<y>.png, two panels like the paper's Figure "l1_zncc": the ZNCC
// losses left, the photometric L1 loss right, the GT disparity dashed, each curve's
// global minimum dotted.

#include <string>

#include "src/landscape/disparity_sweep.h"
#include "src/landscape/loss_curves.h"

namespace zdepth {

struct CurveRequest {
  int x = 0;
  int y = 0;
  double gt = 0.0;        // GT disparity, <= 0 if unknown
  std::string caption;    // what kind of pixel, shown in the panel titles ("" for none)
  std::string image_name; // e.g. "aloe"
};

// Writes both files into out_dir and prints one line per loss (global minimum, strict
// local minima, GT basin width) to stdout. Returns the PNG's path.
std::string WriteCurveReport(const LandscapeImages& images, const DisparitySweep& sweep,
                             const CurveRequest& request, const std::string& out_dir);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_LOSS_LANDSCAPE_CURVE_REPORT_H_
