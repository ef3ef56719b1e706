#ifndef ZDEPTH_SRC_WORLD_MATERIAL_H_
#define ZDEPTH_SRC_WORLD_MATERIAL_H_

// Surface materials of the synthetic street and their albedo (reflectance in [0, 1] per
// RGB channel). Procedural textures are band-limited by the pixel footprint (see
// FractalNoise), so distant surfaces fade to their mean instead of aliasing. Some materials
// are textureless (plaster, car paint, glass) and some dark (glass, shadowed arcades) on
// purpose: that is where a photometric loss has nothing to match and confidence must drop.

#include <cstdint>

#include "src/world/vec3.h"

namespace zdepth {
namespace world {

class TextureLibrary;

enum class Material : std::uint8_t {
  kAsphalt,   // road: dark fine noise
  kPaving,    // sidewalk: 0.5 m slabs with dark joints
  kGrass,     // verges and lots beyond the sidewalk
  kBrick,     // façades: running-bond bricks with mortar
  kPlaster,   // façades: plain, textureless
  kConcrete,  // façades: coarse noise
  kFoliage,   // tree crowns: high-frequency blotches
  kBark,      // trunks
  kCarPaint,  // car bodies: uniform colour
  kGlass,     // car windows: dark and textureless
  kMetal,     // poles, lamp arms
  kPhoto,     // façades from a photograph of --textures
  kLaneMark,  // white road paint (set by the ground shader, never on a primitive)
};

struct Surface {
  Material material = Material::kPlaster;
  Vec3 colour{0.6, 0.6, 0.6};  // base albedo the texture modulates
  std::uint32_t seed = 0;
  bool windows = false;        // façade window grid on vertical faces
  int photo = -1;              // kPhoto: index into the TextureLibrary
};

// Albedo at surface coordinates (u, v) in metres with normal n; footprint = world size of
// one pixel there (metres). photos may be null when no kPhoto surface exists.
Vec3 Albedo(const Surface& surface, double u, double v, const Vec3& n, double footprint,
            const TextureLibrary* photos);

// Mean grey albedo of a material's colour: the velodyne's reflectance channel.
double Reflectance(const Surface& surface);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_MATERIAL_H_
