#ifndef ZDEPTH_SRC_IMAGE_CV_CONVERT_H_
#define ZDEPTH_SRC_IMAGE_CV_CONVERT_H_

// Conversions between OpenCV matrices (interleaved, BGR) and Image (planar, RGB, [0,1]).

#include <opencv2/core.hpp>

#include "src/image/image.h"

namespace zdepth {

// 8U (/255), 16U (/65535) or 32F (as is); 1, 3 or 4 channels (alpha dropped).
Image FromMat(const cv::Mat& mat);

// One channel of an image as a CV_32F matrix (a copy).
cv::Mat ChannelToMat(const Image& image, int c);

// 8-bit BGR (or grey) matrix with intensities scaled by 255 and saturated.
cv::Mat ToMat8U(const Image& image);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IMAGE_CV_CONVERT_H_
