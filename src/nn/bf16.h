#ifndef ZDEPTH_SRC_NN_BF16_H_
#define ZDEPTH_SRC_NN_BF16_H_

// bfloat16: the top 16 bits of an IEEE float (sign, 8 exponent bits, 7 mantissa bits), the
// operand format of the --precision bf16 convolutions (conv_precision.h). The rounding is
// that of AVX512_BF16's VCVTNEPS2BF16, so that the portable and the vector packing agree:
// round to nearest, ties to even; a NaN stays a (quiet) NaN; a denormal input becomes a zero
// of its sign (the instruction treats denormals as zero).

#include <cstdint>
#include <cstring>

namespace zdepth::nn {

inline std::uint16_t Bf16Bits(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof(u));
  if ((u & 0x7F800000u) == 0x7F800000u && (u & 0x007FFFFFu) != 0u)
    return static_cast<std::uint16_t>((u >> 16) | 0x0040u);
  if ((u & 0x7F800000u) == 0u) return static_cast<std::uint16_t>((u >> 16) & 0x8000u);
  u += 0x7FFFu + ((u >> 16) & 1u);
  return static_cast<std::uint16_t>(u >> 16);
}

inline float Bf16ToFloat(std::uint16_t bits) {
  const std::uint32_t u = static_cast<std::uint32_t>(bits) << 16;
  float x;
  std::memcpy(&x, &u, sizeof(x));
  return x;
}

// The float x becomes as a bf16 operand.
inline float RoundToBf16(float x) { return Bf16ToFloat(Bf16Bits(x)); }

// Two bf16 in the 32-bit word of a VDPBF16PS pair: `even` (the lower reduction index) in the
// low half.
inline std::uint32_t Bf16Pair(float even, float odd) {
  return static_cast<std::uint32_t>(Bf16Bits(even)) | (static_cast<std::uint32_t>(Bf16Bits(odd)) << 16);
}

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_BF16_H_
