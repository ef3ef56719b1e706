#ifndef ZDEPTH_SRC_WORLD_CAMERA_RENDERER_H_
#define ZDEPTH_SRC_WORLD_CAMERA_RENDERER_H_

// Renders one rectified camera of the rig: linear radiance and exact depth.
//
// Each pixel's centre ray (pixel i at u = i + 1, see kitti_rig.h) gives its depth Z in the
// camera's rectified frame (0 where it sees the sky or nothing nearer than max_depth) and
// a first colour. Pixels whose centre hit differs from a 4-neighbour's (another primitive,
// or a depth more than edge_depth_ratio apart) are anti-aliased by averaging a 2 x 2 grid
// of sub-pixel rays; textures are band-limited by the footprint (hash_noise.h). Rows are
// rendered in parallel; every pixel is a pure function of the scene, so the result does
// not depend on the thread count.

#include <vector>

#include "src/image/image.h"
#include "src/world/kitti_rig.h"
#include "src/world/shading.h"

namespace zdepth {
namespace world {

struct RenderSettings {
  bool antialias = true;
  double edge_depth_ratio = 0.02;
  double max_depth = 250.0;  // below the KITTI PNG limit of 65535 / 256 m
  int tile = 16;
};

struct CameraFrame {
  Image radiance;            // 3 channels, linear
  std::vector<float> depth;  // H * W, row-major, metres; 0 = no depth
  std::vector<int> hit;      // H * W: primitive index, kHitGround or kHitNothing
  int antialiased_pixels = 0;
};

// world_from_rect0: pose of the rectified camera-0 frame in the world.
CameraFrame RenderCamera(const ShadingContext& context, const RectifiedCamera& camera,
                         const Rigid& world_from_rect0, const RenderSettings& settings);

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_CAMERA_RENDERER_H_
