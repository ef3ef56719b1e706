#ifndef ZDEPTH_SRC_KITTI_LITTLE_ENDIAN_H_
#define ZDEPTH_SRC_KITTI_LITTLE_ENDIAN_H_

// Little-endian encoding of the binary KITTI/NumPy formats, independent of the host's
// byte order (the value is assembled from bytes, never reinterpreted in place).

#include <cstdint>
#include <cstring>
#include <string>

namespace zdepth::kitti {

inline std::uint32_t LoadLe32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
}

inline std::uint16_t LoadLe16(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return static_cast<std::uint16_t>(b[0] | b[1] << 8);
}

inline float LoadLeFloat(const char* p) {
  const std::uint32_t bits = LoadLe32(p);
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

inline void AppendLe32(std::uint32_t v, std::string* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

inline void AppendLe16(std::uint16_t v, std::string* out) {
  out->push_back(static_cast<char>(v & 0xffu));
  out->push_back(static_cast<char>(v >> 8));
}

inline void AppendLeFloat(float v, std::string* out) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  AppendLe32(bits, out);
}

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_LITTLE_ENDIAN_H_
