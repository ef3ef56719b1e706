#include "src/world/view_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace zdepth {
namespace world {
namespace {

struct ScreenBounds {
  double x0, x1, y0, y1, min_depth;
  bool visible;
};

// Bounds of a primitive's bounding box in the view, clipped to depth >= near for a pinhole.
ScreenBounds Project(const View& v, const Primitive& p) {
  Vec3 corners[8];
  BoundingCorners(p, corners);
  Vec3 q[8];
  for (int k = 0; k < 8; ++k) q[k] = v.R * (corners[k] - v.origin);
  ScreenBounds b{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                 std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                 std::numeric_limits<double>::max(), false};
  auto add = [&](const Vec3& c) {
    double x, y;
    if (v.orthographic) {
      x = v.fx * c.x + v.cx;
      y = v.fy * c.y + v.cy;
    } else {
      x = v.fx * c.x / c.z + v.cx;
      y = v.fy * c.y / c.z + v.cy;
    }
    b.x0 = std::min(b.x0, x);
    b.x1 = std::max(b.x1, x);
    b.y0 = std::min(b.y0, y);
    b.y1 = std::max(b.y1, y);
    b.min_depth = std::min(b.min_depth, c.z);
    b.visible = true;
  };
  if (v.orthographic) {
    for (const Vec3& c : q) add(c);
    return b;
  }
  for (const Vec3& c : q)
    if (c.z >= v.near) add(c);
  // Edges (corner indices differing in one bit) crossing the near plane add their crossing.
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1) {
      const int c = a | bit;
      if (c == a) continue;
      const Vec3& p0 = q[a];
      const Vec3& p1 = q[c];
      if ((p0.z < v.near) == (p1.z < v.near)) continue;
      const double w = (v.near - p0.z) / (p1.z - p0.z);
      add(p0 + w * (p1 - p0));
    }
  return b;
}

}  // namespace

ViewIndex::ViewIndex(const View& view, const std::vector<Primitive>& primitives, int tile_size)
    : view_(view), tile_(tile_size) {
  tiles_x_ = (view.width + tile_ - 1) / tile_;
  tiles_y_ = (view.height + tile_ - 1) / tile_;
  const int tiles = tiles_x_ * tiles_y_;
  struct Range {
    int tx0, tx1, ty0, ty1;
    double depth;
  };
  std::vector<Range> ranges(primitives.size(), Range{0, -1, 0, -1, 0.0});
  std::vector<int> counts(tiles + 1, 0);
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const ScreenBounds b = Project(view, primitives[i]);
    if (!b.visible) continue;
    // One pixel of margin: the bounds are conservative, a ray near a tile edge still finds it.
    const double x0 = std::max(b.x0 - 1.0, -0.5), x1 = std::min(b.x1 + 1.0, view.width - 0.5);
    const double y0 = std::max(b.y0 - 1.0, -0.5), y1 = std::min(b.y1 + 1.0, view.height - 0.5);
    if (x0 > x1 || y0 > y1) continue;
    Range& r = ranges[i];
    r.tx0 = static_cast<int>((x0 + 0.5) / tile_);
    r.tx1 = std::min(tiles_x_ - 1, static_cast<int>((x1 + 0.5) / tile_));
    r.ty0 = static_cast<int>((y0 + 0.5) / tile_);
    r.ty1 = std::min(tiles_y_ - 1, static_cast<int>((y1 + 0.5) / tile_));
    r.depth = b.min_depth;
    for (int ty = r.ty0; ty <= r.ty1; ++ty)
      for (int tx = r.tx0; tx <= r.tx1; ++tx) ++counts[ty * tiles_x_ + tx + 1];
  }
  offsets_.assign(tiles + 1, 0);
  for (int t = 0; t < tiles; ++t) offsets_[t + 1] = offsets_[t] + counts[t + 1];
  entries_.resize(offsets_[tiles]);
  std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const Range& r = ranges[i];
    for (int ty = r.ty0; ty <= r.ty1; ++ty)
      for (int tx = r.tx0; tx <= r.tx1; ++tx)
        entries_[fill[ty * tiles_x_ + tx]++] = Entry{static_cast<int>(i), r.depth};
  }
  for (int t = 0; t < tiles; ++t) {
    // Stable order by (depth, index): the same lists whatever the thread count.
    std::sort(entries_.begin() + offsets_[t], entries_.begin() + offsets_[t + 1], [](const Entry& a, const Entry& b) {
      return a.min_depth < b.min_depth || (a.min_depth == b.min_depth && a.primitive < b.primitive);
    });
  }
}

void ViewIndex::Candidates(double x, double y, const Entry** begin, const Entry** end) const {
  int tx = static_cast<int>(std::floor((x + 0.5) / tile_));
  int ty = static_cast<int>(std::floor((y + 0.5) / tile_));
  tx = std::min(std::max(tx, 0), tiles_x_ - 1);
  ty = std::min(std::max(ty, 0), tiles_y_ - 1);
  const int t = ty * tiles_x_ + tx;
  *begin = entries_.data() + offsets_[t];
  *end = entries_.data() + offsets_[t + 1];
}

}  // namespace world
}  // namespace zdepth
