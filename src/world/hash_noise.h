#ifndef ZDEPTH_SRC_WORLD_HASH_NOISE_H_
#define ZDEPTH_SRC_WORLD_HASH_NOISE_H_

// Counter-based randomness for the synthetic world: every random value is a pure function
// of (seed, stream, indices), never of a generator's state. That makes each pixel's sensor
// noise, each texture lattice value and each drive's layout independent of the order in
// which threads visit them, so the same seed gives byte-identical files with any thread
// count. The mixer is SplitMix64's finaliser.

#include <cmath>
#include <cstdint>

namespace zdepth {
namespace world {

inline std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline std::uint64_t Hash(std::uint64_t a, std::uint64_t b) { return Mix64(a ^ Mix64(b)); }
inline std::uint64_t Hash(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return Hash(Hash(a, b), c);
}
inline std::uint64_t Hash(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  return Hash(Hash(a, b, c), d);
}

// Uniform in [0, 1) from the top 53 bits.
inline double ToUnit(std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

// Standard normal from two hashes (Box-Muller).
inline double ToGaussian(std::uint64_t h) {
  const double u1 = (static_cast<double>(h >> 40) + 0.5) * (1.0 / 16777216.0);
  const double u2 = static_cast<double>((h >> 16) & 0xFFFFFF) * (1.0 / 16777216.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// A sequential stream of draws for layout generation: draw i of stream s is
// ToUnit(Hash(s, i)), so the layout of drive k does not depend on drives 0..k-1.
class DrawStream {
 public:
  explicit DrawStream(std::uint64_t stream) : stream_(stream) {}
  double Uniform() { return ToUnit(Hash(stream_, counter_++)); }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  bool Chance(double p) { return Uniform() < p; }
  int Index(int n) { return static_cast<int>(Uniform() * n) % n; }

 private:
  std::uint64_t stream_;
  std::uint64_t counter_ = 0;
};

// Approximately standard normal from one hash: the sum of four 16-bit uniforms, centred
// and scaled to unit variance (Irwin-Hall). Tails end at +-3.46 sigma, which is fine for
// sensor noise and cheaper than Box-Muller's log and cos.
inline double ToApproxGaussian(std::uint64_t h) {
  const double sum = static_cast<double>(h & 0xFFFF) + static_cast<double>((h >> 16) & 0xFFFF) +
                     static_cast<double>((h >> 32) & 0xFFFF) + static_cast<double>(h >> 48);
  return (sum / 65536.0 - 2.0) * 1.7320508075688772;
}

// The lattice of value noise: 256 x 256 values in [-1, 1], a pure function of the index.
const float* NoiseLattice();

// 2D value noise in about [-1, 1] on the integer lattice (period 256), smoothstep
// interpolation; seed shifts the lattice.
inline double ValueNoise2(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const std::uint64_t h = Mix64(seed);
  const auto ix = static_cast<std::int64_t>(fx) + static_cast<std::int64_t>(h & 255);
  const auto iy = static_cast<std::int64_t>(fy) + static_cast<std::int64_t>((h >> 8) & 255);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3.0 - 2.0 * tx), sy = ty * ty * (3.0 - 2.0 * ty);
  const float* lattice = NoiseLattice();
  const int x0 = static_cast<int>(ix & 255), x1 = static_cast<int>((ix + 1) & 255);
  const int y0 = static_cast<int>(iy & 255) << 8, y1 = static_cast<int>((iy + 1) & 255) << 8;
  const double v00 = lattice[y0 + x0], v10 = lattice[y0 + x1], v01 = lattice[y1 + x0], v11 = lattice[y1 + x1];
  const double top = v00 + sx * (v10 - v00), bottom = v01 + sx * (v11 - v01);
  return top + sy * (bottom - top);
}

// Band-limited fractal noise: octaves of frequency freq * 2^k whose period is shorter than
// about two footprints (world size of one pixel) are faded out, which is the texture half of
// the anti-aliasing (the other half is supersampling at geometric edges).
inline double FractalNoise(double x, double y, double freq, int octaves, double footprint,
                           std::uint64_t seed) {
  double sum = 0.0, amp = 1.0, norm = 0.0;
  for (int k = 0; k < octaves; ++k) {
    const double period = 1.0 / freq;
    const double fade = std::fmin(1.0, std::fmax(0.0, period / (2.0 * footprint) - 1.0));
    if (fade <= 0.0) break;
    sum += fade * amp * ValueNoise2(x * freq, y * freq, seed + 7919u * k);
    norm += amp;
    amp *= 0.5;
    freq *= 2.0;
  }
  return norm > 0.0 ? sum / norm : 0.0;
}

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_HASH_NOISE_H_
