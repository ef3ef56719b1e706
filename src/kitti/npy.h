#ifndef ZDEPTH_SRC_KITTI_NPY_H_
#define ZDEPTH_SRC_KITTI_NPY_H_

// NumPy .npy files holding a float32 array of shape (N, H, W) in C order: the format the
// community exchanges predictions in (monodepth's disparities.npy: N test images of
// H x W disparities, as a fraction of the image width).
//
// Format (numpy.lib.format, versions 1.0, 2.0 and 3.0): magic "\x93NUMPY", major, minor;
// header length as little-endian uint16 (1.0) or uint32 (2.0, 3.0); the header, a Python
// dict literal {'descr': '<f4', 'fortran_order': False, 'shape': (N, H, W), }; then the
// N*H*W float32 values. The reader parses the dict (single or double quotes, keys in any
// order, trailing commas, exactly these three keys) and accepts only descr '<f4' (also
// '|f4' is rejected: float32 always has a byte order), fortran_order False, rank 3 (and
// rank 2 as N = 1 when asked), and a data size equal to N*H*W*4 bytes; the shape is
// checked against the file size before anything is allocated. Every error is an
// InputError (src/io/stereo_pair.h) naming the file. The writer writes version 1.0 with the
// header padded to a multiple of 64 bytes, as numpy does.

#include <string>
#include <vector>

#include "src/image/image.h"

namespace zdepth::kitti {

struct NpyFloatStack {
  int count = 0;   // N
  int height = 0;  // H
  int width = 0;   // W
  std::vector<float> data;  // N * H * W, C order: data[(n * H + y) * W + x]

  // Map n as a 1-channel Image (std::out_of_range if n is not in [0, count)).
  Image Slice(int n) const;
};

struct NpyReadOptions {
  bool accept_rank2 = false;  // read an (H, W) array as N = 1
};

NpyFloatStack ReadNpyFloatStack(const std::string& path, const NpyReadOptions& options = {});
// The same on bytes in memory; name is used in the messages.
NpyFloatStack ParseNpyFloatStack(const std::string& bytes, const std::string& name,
                                 const NpyReadOptions& options = {});

// The .npy bytes of a stack (version 1.0, '<f4', C order, shape (N, H, W)). Throws
// std::invalid_argument if data.size() != N*H*W or a dimension is negative.
std::string NpyFloatStackBytes(const NpyFloatStack& stack);
// Throws std::runtime_error naming the file if it cannot be written.
void WriteNpyFloatStack(const std::string& path, const NpyFloatStack& stack);

// Stacks 1-channel images of one size (std::invalid_argument otherwise).
NpyFloatStack StackImages(const std::vector<Image>& images);

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_NPY_H_
