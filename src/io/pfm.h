#ifndef ZDEPTH_SRC_IO_PFM_H_
#define ZDEPTH_SRC_IO_PFM_H_

// Portable Float Map, the format of the Middlebury 2014 and Scene Flow disparities:
//   "Pf\n" (1 channel; "PF" = 3 channels, rejected here) "<W> <H>\n" "<scale>\n", then
//   W * H float32 values, rows from the BOTTOM of the image to the top; a negative scale
//   means little-endian, positive big-endian. Middlebury marks unknown disparities with
//   +inf, which is returned as +inf.
//
// Both directions go through OpenCV's imgcodecs PFM codec (grfmt_pfm.cpp, OpenCV 4.6;
// tests/pfm_test.cpp checks it against bytes built by hand). What that codec does:
//   - read (cv::imread with IMREAD_UNCHANGED; without it a float map comes back 8-bit):
//     "Pf" -> CV_32FC1, "PF" -> CV_32FC3 with the file's RGB swapped to BGR; the magic must
//     be followed by exactly '\n', and each of W, H, scale ends at the first whitespace byte
//     (atoi / atof, so trailing junk in a number is ignored and a doubled separator reads
//     as an empty field = 0); scale >= 0 swaps the bytes (big-endian), < 0 does not; the
//     rows are flipped to top-down; every value is DIVIDED BY |scale| (scale 0 is an
//     error). Middlebury, Scene Flow and our files have |scale| = 1, so they come back as
//     stored; a file with |scale| = 2 comes back halved. A size that is not positive (or
//     over 2^20 a side, 2^30 pixels) throws cv::Exception out of imread; a magic other than
//     "Pf"/"PF" + whitespace finds no decoder (empty Mat); a magic not followed by '\n',
//     a scale of 0, or a header or raster cut short return an empty Mat after a line on
//     stderr. The Mat is allocated from the header's size before the raster is read.
//     Trailing bytes are ignored.
//   - write (cv::imwrite / cv::imencode, ".pfm"): 1 or 3 channels ("Pf" / "PF", BGR
//     written as RGB), "<W> <H>\n", scale "-1.000000\n" (little-endian on x86), rows
//     bottom first.
// The hand-written reader this replaced gave the same values for every file with
// |scale| = 1; it differed only in not applying |scale|, in accepting any run of
// whitespace in the header and rejecting junk in a number, and in its error messages
// (the data byte count). ReadPfm still checks the 2-byte magic itself, so that a file of
// another format under a .pfm name (which imread would decode by its own signature) and a
// 3-channel file are reported as such.

#include <string>

#include "src/image/image.h"

namespace zdepth {

// Throws InputError (src/io/stereo_pair.h) "PFM '<path>': <reason>": no such file, not a
// regular file, not a PFM file (no "Pf"/"PF" magic), a 3-channel "PF" file, or "corrupt or
// truncated" for anything OpenCV's decoder rejects (a malformed header, a non-positive
// size, scale 0, fewer data bytes than W * H * 4).
Image ReadPfm(const std::string& path);

// Writes a non-empty 1-channel map as little-endian "Pf" (scale -1). Throws
// std::runtime_error naming the file if the map is not 1-channel or is empty, or if the
// file cannot be written (encoded in memory, then written by WriteFileBytes, because
// OpenCV's file writer does not check its fwrite).
void WritePfm(const std::string& path, const Image& map);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_IO_PFM_H_
