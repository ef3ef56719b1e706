#ifndef ZDEPTH_SRC_WORLD_VIEW_INDEX_H_
#define ZDEPTH_SRC_WORLD_VIEW_INDEX_H_

// The spatial index of the ray caster: for one view (a pinhole camera, a virtual pinhole
// sector of the velodyne, or the sun's orthographic view), every primitive's bounding box
// is projected (clipped at the near plane) and binned into square image tiles; each tile
// lists its primitives by increasing nearest depth. A ray through a tile tests only that
// list and stops at the first primitive that starts behind its nearest hit, so neighbouring
// rays (a row of pixels) walk the same short, cache-resident lists.

#include <vector>

#include "src/world/primitive.h"
#include "src/world/vec3.h"

namespace zdepth {
namespace world {

struct View {
  bool orthographic = false;
  Vec3 origin;  // pinhole: optical centre
  Mat3 R;       // world -> view rotation: q = R (p - origin); view z = depth
  // Image coordinates x = fx q.x / q.z + cx (orthographic: fx q.x + cx), pixel i spans
  // [i - 0.5, i + 0.5).
  double fx = 1.0, fy = 1.0, cx = 0.0, cy = 0.0;
  int width = 0, height = 0;
  double near = 0.05;
};

class ViewIndex {
 public:
  struct Entry {
    int primitive;
    double min_depth;
  };

  ViewIndex(const View& view, const std::vector<Primitive>& primitives, int tile_size);

  const View& view() const { return view_; }
  // The candidates of the tile holding image position (x, y) (clamped to the image).
  void Candidates(double x, double y, const Entry** begin, const Entry** end) const;
  int tiles_x() const { return tiles_x_; }
  int tiles_y() const { return tiles_y_; }

 private:
  View view_;
  int tile_;
  int tiles_x_, tiles_y_;
  std::vector<int> offsets_;  // CSR: tile t holds entries_[offsets_[t] .. offsets_[t + 1])
  std::vector<Entry> entries_;
};

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_VIEW_INDEX_H_
