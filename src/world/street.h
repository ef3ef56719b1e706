#ifndef ZDEPTH_SRC_WORLD_STREET_H_
#define ZDEPTH_SRC_WORLD_STREET_H_

// A street's centreline and cross-section. The centreline is the graph y = g(x) of two
// sinusoids with small slopes (gentle curves: radius of curvature >= ~300 m), so world
// points map to street coordinates without a search: s = x along the street, lateral
// l = (y - g(x)) / sqrt(1 + g'(x)^2) (left positive), exact to second order in the
// curvature times l.

#include <vector>

#include "src/world/material.h"
#include "src/world/vec3.h"

namespace zdepth {
namespace world {

struct SideStreet {
  double s = 0.0;           // centre along the main street
  double half_width = 5.0;  // asphalt half width
  int side = 1;             // +1 left, -1 right
};

struct Street {
  double amplitude[2] = {0.0, 0.0};
  double wavelength[2] = {300.0, 500.0};
  double phase[2] = {0.0, 0.0};
  double road_half_width = 5.0;  // asphalt from the centreline to the kerb
  double sidewalk_width = 2.5;
  double lane_offset = 1.8;      // |l| of the lane centres
  std::vector<SideStreet> side_streets;
  Surface asphalt, paving, grass, lane_mark;

  double Offset(double x) const;  // g(x)
  double Slope(double x) const;   // g'(x)
  double Heading(double x) const { return std::atan(Slope(x)); }

  // World point at street coordinates (s, l) and height z.
  Vec3 ToWorld(double s, double l, double z) const;
  // Lateral coordinate of a world point.
  double Lateral(double x, double y) const;

  // Ground surface at world (x, y): asphalt, sidewalk paving, or grass beyond it, and the
  // texture coordinates there; *paint in [0, 1] is the pixel's coverage by lane markings
  // (the shader blends lane_mark over the surface by it).
  Surface GroundSurface(double x, double y, double footprint, double* u, double* v,
                        double* paint) const;
};

}  // namespace world
}  // namespace zdepth

#endif  // ZDEPTH_SRC_WORLD_STREET_H_
