#ifndef ZDEPTH_SRC_VIZ_COLOUR_MAPS_H_
#define ZDEPTH_SRC_VIZ_COLOUR_MAPS_H_

// Pictures of disparity maps and of their errors against ground truth, as 8-bit BGR
// matrices ready for cv::imwrite. Every method of a comparison is drawn with the same
// range, so colours are comparable across pictures.

#include <opencv2/core.hpp>

#include "src/image/image.h"

namespace zdepth {

// Turbo colour map of d / max_disparity (clamped to [0, 1]); pixels without a value
// (HasDisparity false) are black.
cv::Mat ColourDisparity(const Image& disparity, double max_disparity);

// |d - gt| in the bins of the bad-pixel metrics: <= 1 px dark blue, (1, 2] light blue,
// (2, 4] orange, > 4 red; a GT-known pixel without a value is white; GT unknown is black.
// Pixels outside visible (NonOccludedMask) are drawn at half brightness, so the picture
// shows both the "all" and the "nonocc" evaluation sets.
cv::Mat ColourDisparityError(const Image& disparity, const Image& gt, const Image& visible);

// The paper's colour bar for L_PM and confidence ("a colorbar from red to yellow is used to
// represent 0 to 1", confidence figure): t = v clamped to [0, 1] gives BGR
// (0, round(255 t), 255), so 0 is pure red and 1 pure yellow; a non-finite v is black.
cv::Vec3b RedYellow(float v);
// RedYellow of every pixel of a 1-channel map.
cv::Mat ColourRedYellow(const Image& values);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_VIZ_COLOUR_MAPS_H_
