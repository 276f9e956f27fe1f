// Serial topology edits on the SoA mesh: the reference semantics of the GPU insertion and flip passes.
// Every edit keeps the arrays dense: a split rewrites the split triangle(s) in place and appends the new ones.
// In core/ because three layers edit host meshes with them: the serial backend, the driver (finishing flips a
// resource limit interrupted) and -r's Lawson flips of an existing mesh (triangulate/existing_mesh.cpp).
#pragma once
#include <cstdint>
#include <vector>

#include "mesh.h"

namespace gdmr {

// Sets edge i of triangle t to have twin `twin_ref` (GDMR_NONE allowed) and segment mark `seg`, and points the
// twin back at it with the same mark (both sides of an edge always carry the same segment mark).
inline void set_edge(Mesh& m, uint32_t t, uint32_t i, uint32_t twin_ref, uint32_t seg) {
  m.tri_n[3 * t + i] = twin_ref;
  m.tri_seg[3 * t + i] = seg;
  if (twin_ref == GDMR_NONE) return;
  const uint32_t k = 3 * GDMR_EDGE_TRI(twin_ref) + GDMR_EDGE_IDX(twin_ref);
  m.tri_n[k] = GDMR_EDGE_REF(t, i);
  m.tri_seg[k] = seg;
}

// 1-to-3 split of triangle t by the new vertex p (strictly inside). Appends the edges that may now be
// non-Delaunay (the three old edges, opposite p) to `dirty`.
void split_triangle(Mesh& m, uint32_t t, uint32_t p, std::vector<uint32_t>& dirty);

// Splits edge `e` (an edge reference) by the new vertex p lying on it: 2-to-4, or 1-to-2 on the domain boundary.
// Both halves keep the edge's segment mark. Appends the edges that may now be non-Delaunay to `dirty`.
void split_edge(Mesh& m, uint32_t e, uint32_t p, std::vector<uint32_t>& dirty);

// Flips the interior, unconstrained edge `e`, replacing diagonal (a, b) by (c, d). Appends the four outer edges.
void flip_edge(Mesh& m, uint32_t e, std::vector<uint32_t>& dirty);

// True when `e` is an interior unconstrained edge whose far apex lies strictly inside the circumcircle of its
// triangle (exact incircle).
bool edge_needs_flip(const Mesh& m, uint32_t e);

}  // namespace gdmr
