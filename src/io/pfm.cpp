#include "src/io/pfm.h"

#include <cctype>
#include <stdexcept>
#include <utility>

#include "src/io/stereo_pair.h"
#include "src/io/file_bytes.h"
#include "src/kitti/little_endian.h"

namespace zdepth {
namespace {

// One whitespace-delimited header token starting at *pos; the header ends with a single
// whitespace byte after the scale.
bool NextToken(const std::string& bytes, std::size_t* pos, std::string* token) {
  while (*pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[*pos]))) ++*pos;
  const std::size_t start = *pos;
  while (*pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[*pos]))) ++*pos;
  *token = bytes.substr(start, *pos - start);
  return !token->empty() && *pos < bytes.size();
}

}  // namespace

Image ReadPfm(const std::string& path) {
  const std::string bytes = ReadFileBytes(path, "PFM");
  const auto fail = [&](const std::string& why) { return InputError("PFM '" + path + "': " + why); };
  std::size_t pos = 0;
  std::string magic, w_text, h_text, scale_text;
  if (!NextToken(bytes, &pos, &magic) || (magic != "Pf" && magic != "PF")) throw fail("not a PFM file (no 'Pf' header)");
  if (magic == "PF") throw fail("3-channel PFM ('PF'); a disparity map is 1-channel ('Pf')");
  if (!NextToken(bytes, &pos, &w_text) || !NextToken(bytes, &pos, &h_text) || !NextToken(bytes, &pos, &scale_text)) {
    throw fail("truncated header");
  }
  int width = 0, height = 0;
  double scale = 0.0;
  try {
    std::size_t used_w = 0, used_h = 0, used_s = 0;
    width = std::stoi(w_text, &used_w);
    height = std::stoi(h_text, &used_h);
    scale = std::stod(scale_text, &used_s);
    if (used_w != w_text.size() || used_h != h_text.size() || used_s != scale_text.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw fail("malformed header '" + w_text + " " + h_text + " " + scale_text + "'");
  }
  if (width <= 0 || height <= 0 || width > (1 << 16) || height > (1 << 16)) {
    throw fail("size " + w_text + "x" + h_text + " is not in 1..65536");
  }
  if (scale == 0.0) throw fail("scale 0 (its sign gives the byte order)");
  ++pos;  // the single whitespace byte that ends the header
  const std::size_t needed = static_cast<std::size_t>(width) * height * 4;
  if (bytes.size() - pos < needed) {
    throw fail(std::to_string(bytes.size() - pos) + " data bytes, need " + std::to_string(needed) + " for " + w_text +
               "x" + h_text);
  }
  const bool little = scale < 0.0;
  Image map(width, height, 1);
  for (int y = 0; y < height; ++y) {
    float* row = map.row(0, height - 1 - y);  // stored bottom row first
    for (int x = 0; x < width; ++x) {
      const char* p = bytes.data() + pos + (static_cast<std::size_t>(y) * width + x) * 4;
      char le[4] = {p[0], p[1], p[2], p[3]};
      if (!little) std::swap(le[0], le[3]), std::swap(le[1], le[2]);
      row[x] = kitti::LoadLeFloat(le);
    }
  }
  return map;
}

void WritePfm(const std::string& path, const Image& map) {
  if (map.channels != 1) throw std::runtime_error("WritePfm '" + path + "': need a 1-channel map");
  std::string bytes = "Pf\n" + std::to_string(map.width) + " " + std::to_string(map.height) + "\n-1\n";
  for (int y = map.height - 1; y >= 0; --y)
    for (int x = 0; x < map.width; ++x) kitti::AppendLeFloat(map.at(0, y, x), &bytes);
  WriteFileBytes(path, "PFM", bytes);
}

}  // namespace zdepth
