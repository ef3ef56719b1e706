#ifndef ZDEPTH_SRC_LOSSES_DISPARITY_SMOOTHNESS_LOSS_H_
#define ZDEPTH_SRC_LOSSES_DISPARITY_SMOOTHNESS_LOSS_H_

// Edge-aware disparity smoothness L_DS of one view at one scale (paper, Eq. 6), the
// trainer's forward/backward pair; the Ceres reference is EdgeAwareSmoothnessCost.
//
//   l(x, y) = |d(x+1, y) - d(x, y)| w_x(x, y) + |d(x, y+1) - d(x, y)| w_y(x, y)
//   w_x = exp(-|I(x+1, y) - I(x, y)|), w_y likewise (EdgeWeight, mean over channels,
//   from the image of the view the disparity belongs to)
//   L_DS = (1 / (H W)) sum_{x, y} l(x, y)
//
// Forward differences. A pixel in the last column has no x term and one in the last row
// no y term (those terms are 0), but every pixel counts in the mean: the divisor is H W,
// Eq. 6's 1/(xy), not the number of differences.
//
// Units as PatchMatchingForward: disparity * pixels_per_unit is in pixels of this scale.
// Shapes: disparity, loss_map, grad (H, W), row-major. |.| at exactly 0 has derivative
// 0 here (sign(0) = 0).

#include <vector>

#include "src/image/edge_weight.h"
#include "src/image/image.h"

namespace zdepth {

// The constant weights of Eq. 6 for one view: x (H, W), 0 in the last column; y (H, W),
// 0 in the last row. They depend on the image only, so they are computed once per pair.
struct EdgeWeightMaps {
  int width = 0;
  int height = 0;
  std::vector<double> x;
  std::vector<double> y;
};

EdgeWeightMaps ComputeEdgeWeightMaps(const Image& image);
// The same into *maps, reusing its storage.
void ComputeEdgeWeightMaps(const Image& image, EdgeWeightMaps* maps);

// Returns L_DS. disparity (H, W); loss_map (H, W) or null: l(x, y). Backward needs only
// the forward's inputs (the signs of the differences), so there is no cache.
template <typename T>
double DisparitySmoothnessForward(const EdgeWeightMaps& weights, const T* disparity,
                                  double pixels_per_unit, T* loss_map);

// grad_disparity (H, W) += dloss * d L_DS / d disparity. Gathered per pixel (a pixel is
// the forward neighbour of (x-1, y) and (x, y-1)):
//   d L_DS / d d(x, y) = (1/(H W)) [ -sign(d(x+1,y) - d(x,y)) w_x(x,y) + sign(d(x,y) - d(x-1,y)) w_x(x-1,y)
//                                    -sign(d(x,y+1) - d(x,y)) w_y(x,y) + sign(d(x,y) - d(x,y-1)) w_y(x,y-1) ]
template <typename T>
void DisparitySmoothnessBackward(const EdgeWeightMaps& weights, const T* disparity,
                                 double pixels_per_unit, double dloss, T* grad_disparity);

// Row y of the forward (returns the row's sum; loss_row (W) or null) and of the backward (adds
// factor * sum of the bracket above to grad_disparity's row y; factor = dloss / (H W)
// times pixels_per_unit), shared with the fused multi-scale loss.
template <typename T>
double DisparitySmoothnessRow(const EdgeWeightMaps& weights, const T* disparity,
                              double pixels_per_unit, int y, T* loss_row);
template <typename T>
void DisparitySmoothnessBackwardRow(const EdgeWeightMaps& weights, const T* disparity,
                                    double pixels_per_unit, int y, double factor, T* grad_disparity);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LOSSES_DISPARITY_SMOOTHNESS_LOSS_H_
