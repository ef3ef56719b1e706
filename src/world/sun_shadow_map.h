#ifndef ZDEPTH_SRC_WORLD_SUN_SHADOW_MAP_H_
#define ZDEPTH_SRC_WORLD_SUN_SHADOW_MAP_H_

// Cast shadows of the static scene: an orthographic depth map seen from the sun, built once
// per drive by ray casting along the sun direction. A point is lit when it is no deeper
// along the sun rays than the first surface the map saw there; 2 x 2 texels are filtered
// bilinearly (percentage-closer filtering) for soft, alias-free shadow edges.

#include <vector>

#include "src/world/primitive.h"
#include "src/world/view_index.h"

namespace zdepth {
namespace world {

class SunShadowMap {
 public:
  SunShadowMap() = default;
  // Covers the bounding boxes of the primitives and the ground within `ground_margin`
  // metres of them; texels of `texel` metres (grown if the map would exceed max_side).
  SunShadowMap(const std::vector<Primitive>& primitives, const Vec3& to_sun, double texel,
               double ground_margin, int max_side);

  bool empty() const { return depth_.empty(); }
  // Fraction of the sun visible from p, in [0, 1]; 1 outside the map.
  double Visibility(const Vec3& p) const;
  int width() const { return view_.width; }
  int height() const { return view_.height; }

 private:
  View view_;
  std::vector<float> depth_;
  double bias_ = 0.2;
};

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_SUN_SHADOW_MAP_H_
