#include "core/mesh_ops.h"

#include "core/predicates.h"

namespace gdmr {
namespace {

struct TriEdges {
  uint32_t v[3], n[3], s[3];
};
// Triangle t's data rotated so that local edge 0 is its edge i.
TriEdges rotated(const Mesh& m, uint32_t t, uint32_t i) {
  TriEdges r;
  for (uint32_t k = 0; k < 3; ++k) {
    const uint32_t j = (i + k) % 3;
    r.v[k] = m.tri_v[3 * t + j];
    r.n[k] = m.tri_n[3 * t + j];
    r.s[k] = m.tri_seg[3 * t + j];
  }
  return r;
}
void set_vertices(Mesh& m, uint32_t t, uint32_t a, uint32_t b, uint32_t c) {
  m.tri_v[3 * t] = a;
  m.tri_v[3 * t + 1] = b;
  m.tri_v[3 * t + 2] = c;
}
uint32_t append(Mesh& m, uint32_t region) { return m.add_triangle(0, 0, 0, region); }

}  // namespace

void split_triangle(Mesh& m, uint32_t t, uint32_t p, std::vector<uint32_t>& dirty) {
  const TriEdges o = rotated(m, t, 0);
  const uint32_t t1 = append(m, m.tri_region[t]), t2 = append(m, m.tri_region[t]);
  // t = (a, b, p), t1 = (b, c, p), t2 = (c, a, p); edge 0 of each is an old edge.
  set_vertices(m, t, o.v[0], o.v[1], p);
  set_vertices(m, t1, o.v[1], o.v[2], p);
  set_vertices(m, t2, o.v[2], o.v[0], p);
  set_edge(m, t, 0, o.n[0], o.s[0]);
  set_edge(m, t1, 0, o.n[1], o.s[1]);
  set_edge(m, t2, 0, o.n[2], o.s[2]);
  set_edge(m, t, 1, GDMR_EDGE_REF(t1, 2), GDMR_NONE);
  set_edge(m, t1, 1, GDMR_EDGE_REF(t2, 2), GDMR_NONE);
  set_edge(m, t2, 1, GDMR_EDGE_REF(t, 2), GDMR_NONE);
  dirty.insert(dirty.end(), {GDMR_EDGE_REF(t, 0), GDMR_EDGE_REF(t1, 0), GDMR_EDGE_REF(t2, 0)});
}

void split_edge(Mesh& m, uint32_t e, uint32_t p, std::vector<uint32_t>& dirty) {
  const uint32_t t = GDMR_EDGE_TRI(e), u_ref = m.twin(e);
  const TriEdges o = rotated(m, t, GDMR_EDGE_IDX(e));  // o.v = (a, b, c), edge a->b is split
  const uint32_t seg = o.s[0];
  const uint32_t t1 = append(m, m.tri_region[t]);
  // t = (a, p, c), t1 = (p, b, c)
  set_vertices(m, t, o.v[0], p, o.v[2]);
  set_vertices(m, t1, p, o.v[1], o.v[2]);
  set_edge(m, t, 2, o.n[2], o.s[2]);
  set_edge(m, t1, 1, o.n[1], o.s[1]);
  set_edge(m, t, 1, GDMR_EDGE_REF(t1, 2), GDMR_NONE);
  // The halves of a split interior (non-segment) edge may be non-Delaunay; segment halves never flip.
  dirty.insert(dirty.end(), {GDMR_EDGE_REF(t, 2), GDMR_EDGE_REF(t1, 1), GDMR_EDGE_REF(t, 0), GDMR_EDGE_REF(t1, 0)});
  if (u_ref == GDMR_NONE) {
    set_edge(m, t, 0, GDMR_NONE, seg);
    set_edge(m, t1, 0, GDMR_NONE, seg);
    return;
  }
  const uint32_t u = GDMR_EDGE_TRI(u_ref);
  const TriEdges q = rotated(m, u, GDMR_EDGE_IDX(u_ref));  // q.v = (b, a, d)
  const uint32_t u1 = append(m, m.tri_region[u]);
  // u = (b, p, d), u1 = (p, a, d)
  set_vertices(m, u, q.v[0], p, q.v[2]);
  set_vertices(m, u1, p, q.v[1], q.v[2]);
  set_edge(m, u, 2, q.n[2], q.s[2]);
  set_edge(m, u1, 1, q.n[1], q.s[1]);
  set_edge(m, u, 1, GDMR_EDGE_REF(u1, 2), GDMR_NONE);
  set_edge(m, t, 0, GDMR_EDGE_REF(u1, 0), seg);   // a->p  with  p->a
  set_edge(m, t1, 0, GDMR_EDGE_REF(u, 0), seg);   // p->b  with  b->p
  dirty.insert(dirty.end(), {GDMR_EDGE_REF(u, 2), GDMR_EDGE_REF(u1, 1)});
}

void flip_edge(Mesh& m, uint32_t e, std::vector<uint32_t>& dirty) {
  const uint32_t t = GDMR_EDGE_TRI(e), u_ref = m.twin(e), u = GDMR_EDGE_TRI(u_ref);
  const TriEdges o = rotated(m, t, GDMR_EDGE_IDX(e));      // (a, b, c)
  const TriEdges q = rotated(m, u, GDMR_EDGE_IDX(u_ref));  // (b, a, d)
  // t = (c, a, d), u = (d, b, c); the new diagonal is edge 2 of both.
  set_vertices(m, t, o.v[2], o.v[0], q.v[2]);
  set_vertices(m, u, q.v[2], o.v[1], o.v[2]);
  set_edge(m, t, 0, o.n[2], o.s[2]);
  set_edge(m, t, 1, q.n[1], q.s[1]);
  set_edge(m, u, 0, q.n[2], q.s[2]);
  set_edge(m, u, 1, o.n[1], o.s[1]);
  set_edge(m, t, 2, GDMR_EDGE_REF(u, 2), GDMR_NONE);
  dirty.insert(dirty.end(), {GDMR_EDGE_REF(t, 0), GDMR_EDGE_REF(t, 1), GDMR_EDGE_REF(u, 0), GDMR_EDGE_REF(u, 1)});
}

bool edge_needs_flip(const Mesh& m, uint32_t e) {
  const uint32_t t = GDMR_EDGE_TRI(e), i = GDMR_EDGE_IDX(e);
  const uint32_t tw = m.tri_n[3 * t + i];
  if (tw == GDMR_NONE || m.tri_seg[3 * t + i] != GDMR_NONE) return false;
  const Vec2 a = m.points[m.tri_v[3 * t + i]], b = m.points[m.tri_v[3 * t + (i + 1) % 3]];
  const Vec2 c = m.points[m.tri_v[3 * t + (i + 2) % 3]], d = m.points[m.apex(tw)];
  return incircle(a, b, c, d) > 0;
}

}  // namespace gdmr
