#ifndef ZDEPTH_SRC_INFERENCE_DISPARITY_POST_PROCESS_H_
#define ZDEPTH_SRC_INFERENCE_DISPARITY_POST_PROCESS_H_

// Godard et al.'s test-time post-processing (monodepth, "post_process_disparity"): the
// network also sees the mirrored image, its left-view disparity is mirrored back, and the
// two are averaged, except near the image's left and right edges, where one of them is
// unreliable (the stereo occlusion band of the view the disparity came from):
//   u = x / (W - 1) in [0, 1]                      (a ramp, the same on every row)
//   a(x) = 1 - clip(20 (u - 0.05), 0, 1)           1 on the leftmost 5 %, 0 beyond 10 %
//   b(x) = a(W - 1 - x)                            the mirrored ramp
//   out = b d + a d_f + (1 - a - b) (d + d_f) / 2,  d_f(x) = d_flipped(W - 1 - x)
// so the left edge takes the mirrored prediction, the right edge the direct one, and the
// middle their mean.

namespace zdepth {

// disparity, disparity_of_flipped, out: (height, width) planes; out may alias neither.
void PostProcessDisparity(const float* disparity, const float* disparity_of_flipped, int height, int width, float* out);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_INFERENCE_DISPARITY_POST_PROCESS_H_
