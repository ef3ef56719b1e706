#ifndef ZDEPTH_SRC_IO_PFM_H_
#define ZDEPTH_SRC_IO_PFM_H_

// Portable Float Map, the format of the Middlebury 2014 and Scene Flow disparities:
//   "Pf\n" (1 channel; "PF" = 3 channels, rejected here) "<W> <H>\n" "<scale>\n", then
//   W * H float32 values, rows from the BOTTOM of the image to the top; a negative scale
//   means little-endian, positive big-endian; |scale| is not applied to the values.
// Middlebury marks unknown disparities with +inf; ReadPfm returns values as stored.

#include <string>

#include "src/image/image.h"

namespace zdepth {

// Throws InputError (src/io/stereo_pair.h) naming the file: missing, not "Pf", a malformed
// header, a non-positive size, or fewer bytes than W * H * 4 after the header.
Image ReadPfm(const std::string& path);

// Writes a 1-channel map as little-endian "Pf" (scale -1). Throws std::runtime_error
// naming the file if it cannot be written.
void WritePfm(const std::string& path, const Image& map);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_PFM_H_
