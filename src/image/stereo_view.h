#ifndef ZDEPTH_SRC_IMAGE_STEREO_VIEW_H_
#define ZDEPTH_SRC_IMAGE_STEREO_VIEW_H_

// Which view of a rectified pair a per-pixel loss belongs to, and where it samples the
// other view (Eq. 1, x_r = x_l - d): a left pixel reads the right image at x - d_l, a
// right pixel reads the left image at x + d_r. Both disparities are non-negative for a
// scene in front of the cameras.

namespace zdepth {

enum class View { kLeft, kRight };

// The sign s of source_x = x + s * d: -1 for the left view, +1 for the right view.
inline double SampleDirection(View view) { return view == View::kLeft ? -1.0 : 1.0; }

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_STEREO_VIEW_H_
