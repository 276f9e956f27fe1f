// The one mesh representation: struct-of-arrays laid out exactly as the GPU buffers (see layout.h).
#pragma once
#include <cstdint>
#include <vector>

#include "layout.h"
#include "no_init_allocator.h"
#include "pslg.h"

namespace gdmr {

struct Mesh {
  // --- per vertex -------------------------------------------------------------------------------------------
  MeshArray<Vec2> points;          // double2, as the GPU's points buffer
  MeshArray<uint32_t> vert_kind;   // GDMR_VERT_INPUT / GDMR_VERT_FREE / segment id
  // --- per triangle (3 entries each for tri_v, tri_n, tri_seg) -----------------------------------------------
  MeshArray<uint32_t> tri_v;
  MeshArray<uint32_t> tri_n;
  MeshArray<uint32_t> tri_seg;
  MeshArray<uint32_t> tri_region;
  // --- constant input tables --------------------------------------------------------------------------------
  std::vector<Segment> segments;     // input segments (endpoints are input vertex ids)
  std::vector<Region> regions;       // region table indexed by tri_region
  uint32_t num_input_vertices = 0;   // points[0 .. num_input_vertices) are the input vertices, in input order

  uint32_t num_triangles() const { return static_cast<uint32_t>(tri_v.size() / 3); }
  uint32_t num_vertices() const { return static_cast<uint32_t>(points.size()); }
  uint32_t num_steiner() const { return num_vertices() - num_input_vertices; }

  uint32_t v(uint32_t t, uint32_t i) const { return tri_v[3 * t + i]; }
  uint32_t org(uint32_t edge_ref) const { return tri_v[3 * GDMR_EDGE_TRI(edge_ref) + GDMR_EDGE_IDX(edge_ref)]; }
  uint32_t dst(uint32_t edge_ref) const {
    return tri_v[3 * GDMR_EDGE_TRI(edge_ref) + (GDMR_EDGE_IDX(edge_ref) + 1) % 3];
  }
  uint32_t apex(uint32_t edge_ref) const {
    return tri_v[3 * GDMR_EDGE_TRI(edge_ref) + (GDMR_EDGE_IDX(edge_ref) + 2) % 3];
  }
  uint32_t twin(uint32_t edge_ref) const { return tri_n[3 * GDMR_EDGE_TRI(edge_ref) + GDMR_EDGE_IDX(edge_ref)]; }
  uint32_t seg(uint32_t edge_ref) const { return tri_seg[3 * GDMR_EDGE_TRI(edge_ref) + GDMR_EDGE_IDX(edge_ref)]; }

  // Appends a triangle with no neighbours; returns its id.
  uint32_t add_triangle(uint32_t a, uint32_t b, uint32_t c, uint32_t region);
  void reserve_triangles(size_t n);
  // Every per-triangle array to n triangles (new entries zero), every per-vertex array to n vertices.
  void resize_triangles(size_t n);
  void resize_vertices(size_t n);
};

}  // namespace gdmr
