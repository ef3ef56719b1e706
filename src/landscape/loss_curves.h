#ifndef ZDEPTH_SRC_LANDSCAPE_LOSS_CURVES_H_
#define ZDEPTH_SRC_LANDSCAPE_LOSS_CURVES_H_

// The losses of the paper's Figure "l1_zncc", evaluated for one left pixel as functions
// of its disparity d, each through the functor of cost_functions/ (called with double;
// no second implementation of any loss):
//
//   l1       PhotometricL1Cost on the colour views: |I_l(x,y) - I_r(x-d,y)|, mean over
//            channels (the view-reconstruction loss, Eq. 5, of one pixel)
//   zncc<n>  ZnccPatchCost on the grey views, n x n patch, n = 5, 7, 9, 11 (Eq. 3-4)
//   zncc_ms  the paper's multi-scale patch loss ("Patch Size"): the mean over pyramid
//            levels k = 0..3 (full, 1/2, 1/4, 1/8) of ZnccPatchCost with n_k = 5, 5, 7, 9
//            at the level-k pixel MapToLevel(x, y) and disparity d * W_k / W_0.
//
// Multi-scale pixel rule (MapToLevel): the level-k pixel whose area holds the centre of
// level-0 pixel (x, y): x_k = min(floor((x + 0.5) W_k / W_0), W_k - 1), and the same for
// y with heights. A pyramid level k averages the level-0 pixels it covers, so this is the
// level-k sample the level-0 pixel contributed to.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cost_functions/photometric_l1_cost.h"
#include "cost_functions/zncc_patch_cost.h"
#include "src/image/image.h"
#include "src/image/pyramid.h"
#include "src/landscape/disparity_sweep.h"

namespace zdepth {

constexpr int kNumLosses = 6;
enum LossIndex { kL1 = 0, kZncc5, kZncc7, kZncc9, kZncc11, kZnccMultiScale };
inline const std::array<std::string, kNumLosses>& LossNames() {
  static const std::array<std::string, kNumLosses> names = {"l1",     "zncc5",  "zncc7",
                                                            "zncc9",  "zncc11", "zncc_ms"};
  return names;
}
constexpr std::array<int, 4> kSinglePatchSizes = {5, 7, 9, 11};
// The paper's choice, one patch size per pyramid level 0..3.
constexpr std::array<int, kPyramidLevels> kMultiScalePatchSizes = {5, 5, 7, 9};

// The views the losses read: colour for l1, grey pyramids for the ZNCC losses.
struct LandscapeImages {
  std::shared_ptr<const Image> left;  // colour
  std::shared_ptr<const Image> right;
  std::vector<std::shared_ptr<const Image>> left_grey;   // level 0..3
  std::vector<std::shared_ptr<const Image>> right_grey;  // level 0..3

  // Throws InputError if the views differ in size or are too small for 4 levels.
  static LandscapeImages FromPair(const Image& left, const Image& right);
  int width() const { return left->width; }
  int height() const { return left->height; }
};

struct LevelPixel {
  int x = 0;
  int y = 0;
  double disparity_scale = 1.0;  // W_k / W_0
};

LevelPixel MapToLevel(int x, int y, const Image& level0, const Image& level_k);

// Throws InputError naming the pixel and the image size unless 0 <= x < width, 0 <= y < height.
void CheckPixelInside(int x, int y, int width, int height);

// The six functors of one pixel; throws InputError if (x, y) is outside the images.
class PixelLosses {
 public:
  PixelLosses(const LandscapeImages& images, int x, int y);

  // Every loss at disparity d (pixels at level 0), in LossIndex order.
  std::array<double, kNumLosses> Evaluate(double d) const;

 private:
  PhotometricL1Cost l1_;
  std::vector<ZnccPatchCost> single_;       // kSinglePatchSizes at level 0
  std::vector<ZnccPatchCost> multi_;        // kMultiScalePatchSizes at levels 0..3
  std::vector<double> multi_disparity_scale_;
};

// curves[loss][i] = that loss at sweep.at(i).
using LossCurves = std::array<std::vector<double>, kNumLosses>;
LossCurves EvaluateCurves(const LandscapeImages& images, int x, int y, const DisparitySweep& sweep);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LANDSCAPE_LOSS_CURVES_H_
