#include "src/io/pfm.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "src/io/file_bytes.h"
#include "src/io/stereo_pair.h"

namespace zdepth {

Image ReadPfm(const std::string& path) {
  const std::string name = "PFM '" + path + "': ";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(name + "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(name + "not a regular file");
  // The magic only (the header and raster are OpenCV's): imread picks its codec by the file's
  // signature, so a PNG or TIFF named .pfm would otherwise be decoded as one; and a 3-channel
  // "PF" gets its own message.
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(name + "cannot open the file");
    char magic[2] = {0, 0};
    in.read(magic, 2);
    if (in.gcount() != 2 || magic[0] != 'P' || (magic[1] != 'f' && magic[1] != 'F')) {
      throw InputError(name + "not a PFM file (no 'Pf' header)");
    }
    if (magic[1] == 'F') throw InputError(name + "3-channel PFM ('PF'); a disparity map is 1-channel ('Pf')");
  }
  cv::Mat raw;
  try {
    raw = cv::imread(path, cv::IMREAD_UNCHANGED);  // any other flag converts the floats to 8-bit
  } catch (const cv::Exception& e) {
    throw InputError(name + "corrupt or truncated (OpenCV: " + e.err + ")");
  }
  if (raw.empty()) {
    throw InputError(name + "corrupt or truncated (OpenCV's PFM decoder rejected the header or ran out of data)");
  }
  if (raw.type() != CV_32FC1) {
    throw InputError(name + "decoded as " + std::to_string(raw.channels()) + " channel(s) of OpenCV depth " +
                     std::to_string(raw.depth()) + ", not a 1-channel float map");
  }
  Image map(raw.cols, raw.rows, 1);
  for (int y = 0; y < raw.rows; ++y) {
    std::memcpy(map.row(0, y), raw.ptr<float>(y), sizeof(float) * static_cast<std::size_t>(raw.cols));
  }
  return map;
}

void WritePfm(const std::string& path, const Image& map) {
  if (map.channels != 1) throw std::runtime_error("WritePfm '" + path + "': need a 1-channel map");
  if (map.width <= 0 || map.height <= 0 || map.data.size() != map.plane_size()) {
    throw std::runtime_error("WritePfm '" + path + "': empty map");
  }
  // A header over the map's own storage (1 channel: rows of width floats); imencode only reads it.
  const cv::Mat view(map.height, map.width, CV_32FC1, const_cast<float*>(map.data.data()));
  std::vector<unsigned char> encoded;
  bool encoded_ok = false;
  std::string why = "imencode returned false";
  try {
    encoded_ok = cv::imencode(".pfm", view, encoded);
  } catch (const cv::Exception& e) {
    why = e.err;
  }
  if (!encoded_ok || encoded.empty()) throw std::runtime_error("WritePfm '" + path + "': OpenCV could not encode it (" + why + ")");
  WriteFileBytes(path, "PFM", std::string(encoded.begin(), encoded.end()));
}

}  // namespace zdepth
