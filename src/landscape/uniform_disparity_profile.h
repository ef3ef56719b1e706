#ifndef ZDEPTH_SRC_LANDSCAPE_UNIFORM_DISPARITY_PROFILE_H_
#define ZDEPTH_SRC_LANDSCAPE_UNIFORM_DISPARITY_PROFILE_H_

// The training loss of whole disparity fields, as the trainer computes it
// (StereoLossForwardBackward: every scale, both views, Eq. 2 or its SSIM + L1 variant):
//   - uniform fields d = c (both views, every scale) for c on a sweep, and
//   - the GT field (left from the GT, right by forward warping, area-downsampled).
// It shows the landscape a network starts in. DepthNet's untrained output is
// 0.3 sigmoid(~0), about 0.15 of the width everywhere, several times the GT disparity of a
// KITTI-like scene, so the slope dL/dc there is the direction in which the first gradient
// steps move the whole field: towards the GT, or away from it.

#include <array>
#include <string>
#include <vector>

#include "src/image/image.h"
#include "src/image/pyramid.h"
#include "src/losses/paper_loss.h"

namespace zdepth {

// The three training losses of the study (experiments/study/runs.txt), as train's --loss
// names them: zncc (Eq. 2), l1 (Eq. 2 with w_p = 0), ssim_l1 (Godard et al.'s appearance term).
struct NamedLoss {
  std::string name;
  StereoLossOptions options;
};
std::vector<NamedLoss> StudyLosses();

// The right view's disparity field from the left one (both (H, W), in a unit of which
// pixels_per_unit make a pixel: W for width fractions, 1 for pixels): each left pixel x
// lands on the right pixel round(x - d pixels_per_unit); where several land, the largest
// disparity (the nearest surface) wins. Right pixels nobody lands on (seen only by the right
// camera: what the left view's nearer surfaces hide) take the nearest landed value to their
// right, the background beside the occluder; with none to the right, the nearest to the left.
std::vector<float> RightViewDisparity(const std::vector<float>& left, int width, int height,
                                      double pixels_per_unit);

// The (2, H_s, W_s) fields of every pyramid level from full-size (H, W) left and right
// fields: level s is the mean of each 2^s x 2^s block (the sizes of src/image/pyramid.h).
std::array<std::vector<float>, kPyramidLevels> MultiScaleFields(const std::vector<float>& left,
                                                                const std::vector<float>& right, int width,
                                                                int height);

// One pair's profile for one loss.
struct UniformDisparityProfile {
  std::vector<double> c;         // the sweep, width fractions
  std::vector<LossTerms> uniform;  // [i]: the loss of d = c[i] everywhere
  LossTerms gt;                    // the loss of the GT field
};

// left, right: the network's input (RGB, [0, 1], the same size); gt_left: (H, W) left GT
// disparity in width fractions (0 where unknown is taken as 0: far); c: the sweep.
// Throws std::invalid_argument on mismatched sizes or an empty sweep.
std::vector<UniformDisparityProfile> ProfilePair(const Image& left, const Image& right,
                                                 const std::vector<float>& gt_left, const std::vector<double>& c,
                                                 const std::vector<NamedLoss>& losses);

// The sweep c = 0, step, ..., up to c_max (inclusive within step / 2).
std::vector<double> UniformSweep(double c_max, double step);

// Where plain descent on a sampled curve stops from the sample nearest to `start`: moving
// to the lower neighbour while one is lower. Returns the index reached.
int DescendFrom(const std::vector<double>& curve, int start);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LANDSCAPE_UNIFORM_DISPARITY_PROFILE_H_
