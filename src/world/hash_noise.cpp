#include "src/world/hash_noise.h"

#include <vector>

namespace zdepth {
namespace world {

const float* NoiseLattice() {
  static const std::vector<float> lattice = [] {
    std::vector<float> v(256 * 256);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(2.0 * ToUnit(Mix64(i + 0x1A77ull)) - 1.0);
    return v;
  }();
  return lattice.data();
}

}  // namespace world
}  // namespace zdepth
