#ifndef ZDEPTH_SRC_EVAL_NARROW_FOREGROUND_H_
#define ZDEPTH_SRC_EVAL_NARROW_FOREGROUND_H_

// Does a predicted disparity resolve the thin things of a scene (poles, trunks, far cars)?
// Whole-image metrics cannot say: a pole covers well under 1 % of an image, so a net that
// paints the building behind it over the pole loses almost nothing in abs_rel or D1-all.
//
// Narrow foreground (from the dense GT disparity g in px, row by row):
//   pixel (x, y) is narrow foreground when g(x, y) > 0, both g(x - o, y) and g(x + o, y)
//   are known (> 0, inside the image), and
//       g(x, y) > r * b(x, y),   b(x, y) = max(g(x - o, y), g(x + o, y)),
//   i.e. something at least r times nearer than what lies o px to its left and to its
//   right: an object narrower than 2 o px standing in front of a farther background.
//   b is the disparity of that background, the value a net predicts when it misses the object.
// At KITTI's 1242 px width with o = 25 and r = 1.5 this takes the world's lamp poles
// (0.17 m, 12 px wide at 10 m) and sign poles (0.07 m) in front of the facades, tree trunks,
// and cars farther than about 40 m; a car's body nearer than that is wider than 50 px.
//
// Scores of a prediction p (px, at the GT's size) over the narrow-foreground pixels:
//   resolved:  p(x, y) - max(p(x - o, y), p(x + o, y)) > (g(x, y) - b(x, y)) / 2: the
//              prediction stands out from its own background by at least half the GT's
//              step. A flat prediction (an untrained net's) or one that paints the
//              background over the object resolves nothing, whatever its level; a
//              prediction biased by a constant keeps what it resolves.
//   D1-inlier: not a KITTI D1 outlier against g (src/eval/d1_error.h, monodepth's rule)

#include <cstddef>
#include <cstdint>
#include <vector>

#include "src/eval/d1_error.h"
#include "src/image/image.h"

namespace zdepth {

struct NarrowForegroundOptions {
  int offset = 25;     // o, px at the GT's width: objects narrower than 2 o
  double ratio = 1.5;  // r: how much nearer than its background the object is
};

struct NarrowForeground {
  std::vector<std::uint8_t> mask;  // row-major H x W, 1 = narrow foreground
  std::vector<float> background;   // b(x, y) px where mask is 1, else 0
  std::size_t pixels = 0;          // ones in mask
  int offset = 0;                  // o it was found with
};

// gt_disparity: 1-channel, px, 0 = unknown. Throws std::invalid_argument for a GT that is
// not 1-channel, offset < 1 or ratio <= 1.
NarrowForeground FindNarrowForeground(const Image& gt_disparity, const NarrowForegroundOptions& options);

struct NarrowForegroundScore {
  std::size_t pixels = 0;      // narrow-foreground pixels scored
  std::size_t resolved = 0;    // the predicted step exceeds half the GT's
  std::size_t d1_inliers = 0;  // not D1 outliers
  double resolved_share() const { return pixels ? static_cast<double>(resolved) / pixels : 0.0; }
  double d1_inlier_share() const { return pixels ? static_cast<double>(d1_inliers) / pixels : 0.0; }
};

// predicted_px: 1-channel, px, the GT's size. Throws std::invalid_argument otherwise.
NarrowForegroundScore ScoreNarrowForeground(const NarrowForeground& narrow, const Image& gt_disparity,
                                            const Image& predicted_px);

// Sum of two scores (pooling images).
NarrowForegroundScore& operator+=(NarrowForegroundScore& total, const NarrowForegroundScore& image);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_NARROW_FOREGROUND_H_
