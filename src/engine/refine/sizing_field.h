// A user sizing field with a gradation bound: target edge lengths h(x, y) sampled on a regular grid, which every
// backend interpolates the same way (bilinear, at a triangle's centroid) to bound triangle areas by
// GDMR_SIZING_AREA_FACTOR h^2, the area of the equilateral triangle of side h.
//
// Sources: point sizes (a size at a point), a size along the input segments, a background mesh with a size per
// vertex (linear on its triangles), and a cap. The grid is then made to satisfy the gradation bound
//   h(n) <= h(m) + g |n - m|   for neighbouring grid nodes n, m (8-neighbour lattice)
// by a Dijkstra sweep from the smallest values outwards, so sizes grow away from where they are small by at most
// g per unit length: g = 0.3 lets an edge grow by 30% of the distance travelled.
//
// Why a grid: the GPU passes need a field they can evaluate in a few loads without a search, identically on every
// backend (the host, GLSL and CUDA repeat the exact arithmetic of sizing_h below, so meshes stay bit-identical).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/layout.h"
#include "../core/mesh.h"
#include "../core/sizing_spec.h"

namespace gdmr {

class SizingGrid {
 public:
  // The buffer exactly as the GPU reads it: GDMR_SIZING_HEADER doubles, then nx * ny node values (layout.h).
  const std::vector<double>& data() const { return data_; }
  uint32_t nx() const { return static_cast<uint32_t>(data_[GDMR_SIZING_NX]); }
  uint32_t ny() const { return static_cast<uint32_t>(data_[GDMR_SIZING_NY]); }
  double spacing() const { return 1.0 / data_[GDMR_SIZING_INV_SPACING]; }
  double node(uint32_t i, uint32_t j) const { return data_[GDMR_SIZING_HEADER + size_t(j) * nx() + i]; }
  double min_h() const { return min_h_; }
  double max_h() const { return max_h_; }

  double h(Vec2 p) const;
  // The area bound of triangle (a, b, c): GDMR_SIZING_AREA_FACTOR h(centroid)^2.
  double area_bound(Vec2 a, Vec2 b, Vec2 c) const;

  // Builds the grid over the bounding box of `domain`'s points (its segments are the boundary for
  // boundary_size). Throws InputError on an unusable spec (non-positive sizes or gradation).
  static SizingGrid build(const SizingSpec& spec, const Mesh& domain);
  // The same field in coordinates multiplied by s (a power of two keeps it exact): for meshing in a scaled frame.
  SizingGrid scaled(double s) const;

 private:
  std::vector<double> data_;
  double min_h_ = 0, max_h_ = 0;
};

// The one formula every backend repeats: bilinear interpolation of the node values, clamped to the grid.
inline double sizing_h(const double* g, Vec2 p) {
  const double nx = g[GDMR_SIZING_NX], ny = g[GDMR_SIZING_NY], inv = g[GDMR_SIZING_INV_SPACING];
  double fx = (p.x - g[GDMR_SIZING_X0]) * inv, fy = (p.y - g[GDMR_SIZING_Y0]) * inv;
  fx = fx < 0.0 ? 0.0 : (fx > nx - 1.0 ? nx - 1.0 : fx);
  fy = fy < 0.0 ? 0.0 : (fy > ny - 1.0 ? ny - 1.0 : fy);
  const double ix = std::min(std::floor(fx), nx - 2.0), iy = std::min(std::floor(fy), ny - 2.0);
  const double u = fx - ix, v = fy - iy;
  const size_t k = GDMR_SIZING_HEADER + static_cast<size_t>(iy) * static_cast<size_t>(nx) + static_cast<size_t>(ix);
  const size_t r = static_cast<size_t>(nx);
  const double lo = g[k] * (1.0 - u) + g[k + 1] * u, hi = g[k + r] * (1.0 - u) + g[k + r + 1] * u;
  return lo * (1.0 - v) + hi * v;
}

inline double sizing_area_bound(const double* g, Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 m{(a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0};
  const double h = sizing_h(g, m);
  return GDMR_SIZING_AREA_FACTOR * h * h;
}

}  // namespace gdmr
