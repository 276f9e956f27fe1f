#include "io/vertex_attributes.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "core/geometry.h"
#include "core/predicates.h"

namespace gdmr {

namespace {

double input_attr(const Pslg& in, uint32_t v, int j) {
  if (v >= in.point_attrs.size() || j >= static_cast<int>(in.point_attrs[v].size())) return 0;
  return in.point_attrs[v][j];
}

bool is_segment_kind(uint32_t k, const Mesh& m) {
  return k != GDMR_VERT_INPUT && k != GDMR_VERT_FREE && k < m.segments.size();
}

// Input vertices and points on segments: the attributes that need no triangle.
void fill_known(const Mesh& m, const Pslg& in, int na, uint32_t upto, std::vector<double>& out,
                std::vector<char>& known) {
  for (uint32_t v = 0; v < upto; ++v) {
    const uint32_t k = m.vert_kind[v];
    double* row = &out[size_t(v) * na];
    if (v < m.num_input_vertices || k == GDMR_VERT_INPUT) {
      for (int j = 0; j < na; ++j) row[j] = input_attr(in, v, j);
    } else if (is_segment_kind(k, m)) {
      const Segment& s = m.segments[k];
      const Vec2 a = m.points[s.a], b = m.points[s.b], p = m.points[v];
      const double len2 = dist2(a, b);
      const double t = len2 > 0 ? std::clamp(dot(p - a, b - a) / len2, 0.0, 1.0) : 0.0;
      for (int j = 0; j < na; ++j) row[j] = (1 - t) * out[size_t(s.a) * na + j] + t * out[size_t(s.b) * na + j];
    } else {
      continue;
    }
    known[v] = 1;
  }
}

// Position along a Hilbert curve over a 2^16 grid: consecutive points in this order are close, so each point
// location walk starts next to its target.
uint64_t hilbert_key(double fx, double fy) {
  const uint32_t n = 1u << 16;
  uint32_t x = static_cast<uint32_t>(std::clamp(fx, 0.0, 1.0) * (n - 1));
  uint32_t y = static_cast<uint32_t>(std::clamp(fy, 0.0, 1.0) * (n - 1));
  uint64_t d = 0;
  for (uint32_t s = n / 2; s > 0; s /= 2) {
    const uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += uint64_t(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {  // rotate the quadrant
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

bool contains(const Mesh& g, uint32_t t, Vec2 p) {
  for (uint32_t i = 0; i < 3; ++i)
    if (orient2d(g.points[g.v(t, i)], g.points[g.v(t, (i + 1) % 3)], p) < 0) return false;
  return true;
}

// Visibility walk in the initial mesh from `t` toward p (exact orientation tests). A walk can end at the
// domain boundary when a hole lies between start and target, or run long in a non-Delaunay (constrained)
// triangulation; then every triangle is tried. Returns GDMR_NONE only when no triangle contains p.
uint32_t locate(const Mesh& g, Vec2 p, uint32_t t) {
  const uint32_t nt = g.num_triangles();
  for (uint32_t steps = 0, rot = 0; steps < 4 * nt + 64; ++steps, ++rot) {
    uint32_t next = GDMR_NONE;
    bool outside = false;
    for (uint32_t k = 0; k < 3; ++k) {
      const uint32_t i = (k + rot) % 3;  // rotating the first edge tried keeps the walk from cycling
      if (orient2d(g.points[g.v(t, i)], g.points[g.v(t, (i + 1) % 3)], p) < 0) {
        outside = true;
        next = g.tri_n[3 * t + i];
        if (next != GDMR_NONE) break;
      }
    }
    if (!outside) return t;
    if (next == GDMR_NONE) break;
    t = GDMR_EDGE_TRI(next);
  }
  for (uint32_t u = 0; u < nt; ++u)
    if (contains(g, u, p)) return u;
  return GDMR_NONE;
}

}  // namespace

std::vector<double> vertex_attributes(const Mesh& m, const Pslg& in, const Mesh* initial) {
  const int na = in.num_point_attrs;
  const uint32_t nv = m.num_vertices();
  if (na <= 0) return {};
  std::vector<double> out(size_t(nv) * na, 0.0);
  std::vector<char> known(nv, 0);
  // The initial mesh's own vertices first (segment points of -D refer to input vertices only), then the rest.
  fill_known(m, in, na, nv, out, known);
  if (!initial || initial->num_triangles() == 0) return out;
  const Mesh& g = *initial;
  const uint32_t ng = std::min(g.num_vertices(), nv);
  for (uint32_t v = 0; v < ng; ++v)
    if (!known[v]) known[v] = 2;  // a free vertex of the initial mesh itself: none is expected; keep 0

  std::vector<uint32_t> todo;
  for (uint32_t v = ng; v < nv; ++v)
    if (!known[v]) todo.push_back(v);
  if (todo.empty()) return out;
  Vec2 lo = g.points[0], hi = g.points[0];
  for (const Vec2& q : g.points) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
  }
  const double sx = hi.x > lo.x ? 1 / (hi.x - lo.x) : 0, sy = hi.y > lo.y ? 1 / (hi.y - lo.y) : 0;
  std::vector<uint64_t> key(todo.size());
  for (size_t i = 0; i < todo.size(); ++i) {
    const Vec2 p = m.points[todo[i]];
    key[i] = hilbert_key((p.x - lo.x) * sx, (p.y - lo.y) * sy);
  }
  std::vector<uint32_t> order(todo.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });

  uint32_t t = 0;
  for (uint32_t i : order) {
    const uint32_t v = todo[i];
    const Vec2 p = m.points[v];
    const uint32_t found = locate(g, p, t);
    if (found == GDMR_NONE) continue;  // outside the initial mesh (cannot happen for a valid mesh): 0
    t = found;
    const uint32_t a = g.v(t, 0), b = g.v(t, 1), c = g.v(t, 2);
    const Vec2 pa = g.points[a], pb = g.points[b], pc = g.points[c];
    const double d = cross(pb - pa, pc - pa);
    const double l1 = cross(p - pa, pc - pa) / d, l2 = cross(pb - pa, p - pa) / d;
    for (int j = 0; j < na; ++j) {
      const double fa = out[size_t(a) * na + j];
      out[size_t(v) * na + j] = fa + l1 * (out[size_t(b) * na + j] - fa) + l2 * (out[size_t(c) * na + j] - fa);
    }
  }
  return out;
}

}  // namespace gdmr
