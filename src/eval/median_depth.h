#ifndef ZDEPTH_SRC_EVAL_MEDIAN_DEPTH_H_
#define ZDEPTH_SRC_EVAL_MEDIAN_DEPTH_H_

// The median ground-truth depth of a training list: the study's constant-prediction
// reference point (every pixel of every test image at the depth a network that ignored
// its input would minimise absolute error with). Read from the dense GT of each line's
// left image (<date>/<drive>/proj_depth/groundtruth/image_02/<frame>.png, KITTI's depth
// encoding uint16 = metres x 256, 0 = none), pooled over all known pixels of all frames.
// The PNG quantises depth to 1/256 m, so a histogram over the 65536 codes gives the exact
// median of the stored values (the lower median for an even count).

#include <cstdint>
#include <string>

namespace zdepth {

struct MedianDepth {
  double metres = 0.0;
  std::int64_t pixels = 0;  // known GT pixels pooled
  int frames = 0;
};

// data_path: the KITTI-layout root; list: monodepth's '<left> <right>' lines relative to it.
// Throws InputError (src/io/stereo_pair.h) naming a missing or malformed list or GT file,
// and when no pixel has GT.
MedianDepth MedianDenseDepth(const std::string& data_path, const std::string& list);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_EVAL_MEDIAN_DEPTH_H_
