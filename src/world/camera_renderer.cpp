#include "src/world/camera_renderer.h"

#include <cmath>

#include "src/world/ray_caster.h"

namespace zdepth {
namespace world {
namespace {

struct Sample {
  Vec3 radiance;
  double depth;
  int hit;
};

class PixelTracer {
 public:
  PixelTracer(const ShadingContext& ctx, const RectifiedCamera& cam, const Rigid& world_from_rect0,
              const RenderSettings& settings)
      : ctx_(ctx), cam_(cam), settings_(settings),
        view_(MakeView(cam, world_from_rect0)),
        index_(view_, *ctx.primitives, settings.tile),
        rotation_(world_from_rect0.R) {}

  // Pixel (i, j) at sub-pixel offset (ox, oy).
  Sample Trace(int i, int j, double ox, double oy) const {
    const double x = i + ox, y = j + oy;
    // P_rect coordinates of the sample: u = x + 1 (pixel convention of kitti_rig.h).
    const Vec3 d_rect{(x + 1.0 - cam_.cx) / cam_.fx, (y + 1.0 - cam_.cy) / cam_.fy, 1.0};
    const Vec3 d = rotation_ * d_rect;
    const RayHit hit = CastRay(index_, *ctx_.primitives, view_.origin, d, x, y, 1.0, settings_.max_depth);
    Sample s;
    s.hit = hit.primitive;
    if (hit.primitive == kHitNothing) {
      s.depth = 0.0;
      s.radiance = SkyRadiance(ctx_.scene->light, Normalized(d));
      return s;
    }
    s.depth = hit.surface.t;  // the direction has rectified depth 1, so t = Z
    const double length = Norm(d);
    const double cosine = std::fabs(Dot(hit.surface.normal, d)) / length;
    const double footprint = hit.surface.t * length / cam_.fx / std::fmax(0.2, cosine);
    s.radiance = SurfaceRadiance(ctx_, hit, view_.origin + hit.surface.t * d, footprint, (1.0 / length) * d);
    return s;
  }

 private:
  static View MakeView(const RectifiedCamera& cam, const Rigid& world_from_rect0) {
    View v;
    v.origin = world_from_rect0 * cam.centre;
    v.R = Transposed(world_from_rect0.R);
    v.fx = cam.fx;
    v.fy = cam.fy;
    v.cx = cam.cx - 1.0;  // index coordinates: pixel i centred at i
    v.cy = cam.cy - 1.0;
    v.width = cam.width;
    v.height = cam.height;
    return v;
  }

  const ShadingContext& ctx_;
  const RectifiedCamera& cam_;
  const RenderSettings& settings_;
  View view_;
  ViewIndex index_;
  Mat3 rotation_;
};

}  // namespace

CameraFrame RenderCamera(const ShadingContext& ctx, const RectifiedCamera& cam, const Rigid& world_from_rect0,
                         const RenderSettings& settings) {
  const int W = cam.width, H = cam.height;
  const PixelTracer tracer(ctx, cam, world_from_rect0, settings);
  CameraFrame out;
  out.radiance = Image(W, H, 3);
  out.depth.assign(static_cast<std::size_t>(W) * H, 0.0f);
  out.hit.assign(static_cast<std::size_t>(W) * H, kHitNothing);
  std::vector<double> depth(static_cast<std::size_t>(W) * H, 0.0);

#pragma omp parallel for schedule(dynamic, 2)
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const Sample s = tracer.Trace(i, j, 0.0, 0.0);
      const std::size_t k = static_cast<std::size_t>(j) * W + i;
      out.hit[k] = s.hit;
      depth[k] = s.depth;
      out.depth[k] = static_cast<float>(s.depth);
      out.radiance.at(0, j, i) = static_cast<float>(s.radiance.x);
      out.radiance.at(1, j, i) = static_cast<float>(s.radiance.y);
      out.radiance.at(2, j, i) = static_cast<float>(s.radiance.z);
    }
  }
  if (!settings.antialias) return out;

  auto differs = [&](std::size_t a, std::size_t b) {
    if (out.hit[a] != out.hit[b]) return true;
    const double da = depth[a], db = depth[b];
    return std::fabs(da - db) > settings.edge_depth_ratio * std::fmax(da, db);
  };
  std::vector<unsigned char> edge(static_cast<std::size_t>(W) * H, 0);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * W + i;
      edge[k] = (i > 0 && differs(k, k - 1)) || (i + 1 < W && differs(k, k + 1)) ||
                (j > 0 && differs(k, k - W)) || (j + 1 < H && differs(k, k + W));
    }
  int count = 0;
#pragma omp parallel for schedule(dynamic, 2) reduction(+ : count)
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * W + i;
      if (!edge[k]) continue;
      Vec3 sum;
      for (int q = 0; q < 4; ++q) {
        const Sample s = tracer.Trace(i, j, (q & 1) ? 0.25 : -0.25, (q & 2) ? 0.25 : -0.25);
        sum = sum + s.radiance;
      }
      out.radiance.at(0, j, i) = static_cast<float>(0.25 * sum.x);
      out.radiance.at(1, j, i) = static_cast<float>(0.25 * sum.y);
      out.radiance.at(2, j, i) = static_cast<float>(0.25 * sum.z);
      ++count;
    }
  }
  out.antialiased_pixels = count;
  return out;
}

}  // namespace world
}  // namespace zdepth
