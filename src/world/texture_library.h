#ifndef ZDEPTH_SRC_WORLD_TEXTURE_LIBRARY_H_
#define ZDEPTH_SRC_WORLD_TEXTURE_LIBRARY_H_

// Photographs used as façade textures (--textures DIR, e.g. the sample images Debian's
// opencv-doc installs). Each photograph is kept as an area pyramid and sampled bilinearly,
// with wrap-around, at the level whose texel matches the pixel footprint (mip-mapping).

#include <string>
#include <vector>

#include "src/image/image.h"
#include "src/world/vec3.h"

namespace zdepth {
namespace world {

class TextureLibrary {
 public:
  TextureLibrary() = default;

  // Every .jpg/.jpeg/.png of dir (sorted by name, not recursive), downscaled to at most
  // max_side pixels; a photograph spans metres_per_image metres of façade. Throws
  // std::runtime_error naming dir if it cannot be listed or holds no readable image.
  static TextureLibrary Load(const std::string& dir, int max_side, double metres_per_image);

  int size() const { return static_cast<int>(photos_.size()); }
  const std::vector<std::string>& names() const { return names_; }

  // RGB at façade coordinates (u, v) metres, footprint metres per pixel.
  Vec3 Sample(int photo, double u, double v, double footprint) const;

 private:
  std::vector<std::vector<Image>> photos_;  // per photograph: its pyramid, finest first
  std::vector<std::string> names_;
  double metres_per_image_ = 4.0;
};

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_TEXTURE_LIBRARY_H_
