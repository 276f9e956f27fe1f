#include "core/mesh.h"

namespace gdmr {

uint32_t Mesh::add_triangle(uint32_t a, uint32_t b, uint32_t c, uint32_t region) {
  const uint32_t t = num_triangles();
  tri_v.insert(tri_v.end(), {a, b, c});
  tri_n.insert(tri_n.end(), {GDMR_NONE, GDMR_NONE, GDMR_NONE});
  tri_seg.insert(tri_seg.end(), {GDMR_NONE, GDMR_NONE, GDMR_NONE});
  tri_region.push_back(region);
  return t;
}

void Mesh::resize_triangles(size_t n) {
  tri_v.resize(3 * n, 0);
  tri_n.resize(3 * n, 0);
  tri_seg.resize(3 * n, 0);
  tri_region.resize(n, 0);
}

void Mesh::resize_vertices(size_t n) {
  points.resize(n, Vec2{});
  vert_kind.resize(n, 0);
}

void Mesh::reserve_triangles(size_t n) {
  tri_v.reserve(3 * n);
  tri_n.reserve(3 * n);
  tri_seg.reserve(3 * n);
  tri_region.reserve(n);
}

}  // namespace gdmr
