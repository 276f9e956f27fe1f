// Meshes built by hand for the checker and adjacency tests: a structured grid whose boundary is the four segments
// of a square, with the lookups and option sets the tests plant defects with.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <string>

#include "check/checker.h"
#include "core/adjacency.h"

namespace gdmr::checker_fixtures {

// n x n unit squares over [0, n]^2, each cut by the diagonal (i, j) -> (i+1, j+1). The four corners are the input
// vertices 0..3 and the four sides are segments 0 (bottom), 1 (right), 2 (top), 3 (left); the other boundary
// vertices are Steiner points on them. All diagonals are cocircular edges, so the mesh is Delaunay only by the
// exact "not strictly inside" rule.
struct Grid {
  int n;
  Mesh mesh;
  Pslg pslg;
  std::vector<uint32_t> ids;  // (j * (n + 1) + i) -> vertex id
  uint32_t id(int i, int j) const { return ids[j * (n + 1) + i]; }
  // Triangle ids of square (i, j): lower-right half, upper-left half.
  uint32_t lower(int i, int j) const { return 2 * (j * n + i); }
  uint32_t upper(int i, int j) const { return 2 * (j * n + i) + 1; }
};

inline Grid make_grid(int n) {
  Grid g;
  g.n = n;
  Mesh& m = g.mesh;
  g.ids.assign((n + 1) * (n + 1), GDMR_NONE);
  const int corners[4][2] = {{0, 0}, {n, 0}, {n, n}, {0, n}};
  for (auto& c : corners) {
    g.ids[c[1] * (n + 1) + c[0]] = m.num_vertices();
    m.points.push_back({double(c[0]), double(c[1])});
    m.vert_kind.push_back(GDMR_VERT_INPUT);
  }
  m.num_input_vertices = 4;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      if (g.ids[j * (n + 1) + i] != GDMR_NONE) continue;
      g.ids[j * (n + 1) + i] = m.num_vertices();
      m.points.push_back({double(i), double(j)});
      uint32_t kind = GDMR_VERT_FREE;
      if (j == 0) kind = 0;
      else if (i == n) kind = 1;
      else if (j == n) kind = 2;
      else if (i == 0) kind = 3;
      m.vert_kind.push_back(kind);
    }
  m.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
  m.reserve_triangles(2 * size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.add_triangle(g.id(i, j), g.id(i + 1, j), g.id(i + 1, j + 1), GDMR_NONE);
      m.add_triangle(g.id(i, j), g.id(i + 1, j + 1), g.id(i, j + 1), GDMR_NONE);
    }
  link_neighbours(m);
  for (uint32_t e = 0; e < m.tri_n.size(); ++e) {
    if (m.tri_n[e] != GDMR_NONE) continue;
    const uint32_t ref = GDMR_EDGE_REF(e / 3, e % 3);
    const Vec2 a = m.points[m.org(ref)], b = m.points[m.dst(ref)];
    if (a.y == 0 && b.y == 0) m.tri_seg[e] = 0;
    else if (a.x == n && b.x == n) m.tri_seg[e] = 1;
    else if (a.y == n && b.y == n) m.tri_seg[e] = 2;
    else if (a.x == 0 && b.x == 0) m.tri_seg[e] = 3;
  }
  g.pslg.points = {{0, 0}, {double(n), 0}, {double(n), double(n)}, {0, double(n)}};
  g.pslg.point_markers = {1, 1, 1, 1};
  g.pslg.segments = m.segments;
  g.pslg.has_segments_section = true;
  return g;
}

// The edge reference of triangle t's edge running a -> b.
inline uint32_t find_edge(const Mesh& m, uint32_t t, uint32_t a, uint32_t b) {
  for (uint32_t i = 0; i < 3; ++i)
    if (m.org(GDMR_EDGE_REF(t, i)) == a && m.dst(GDMR_EDGE_REF(t, i)) == b) return GDMR_EDGE_REF(t, i);
  ADD_FAILURE() << "triangle " << t << " has no edge " << a << " -> " << b;
  return 0;
}

inline CheckOptions full_options(const Grid& g) {
  CheckOptions o;
  o.pslg = &g.pslg;
  o.min_angle_deg = 44.9;
  o.max_area = 0.5;
  o.expected_area = double(g.n) * g.n;
  return o;
}

// True when some reported error contains every one of the given fragments.
inline bool has_error(const CheckReport& r, std::initializer_list<std::string> parts) {
  for (const std::string& e : r.errors) {
    bool all = true;
    for (const std::string& p : parts) all = all && e.find(p) != std::string::npos;
    if (all) return true;
  }
  return false;
}

inline std::string tri_prefix(const Mesh& m, uint32_t t) {
  return "triangle " + std::to_string(t) + " (" + std::to_string(m.v(t, 0)) + ", " + std::to_string(m.v(t, 1)) +
         ", " + std::to_string(m.v(t, 2)) + ")";
}

// ---------------------------------------------------------------------------------------------------------------
// link_neighbours

}  // namespace gdmr::checker_fixtures
