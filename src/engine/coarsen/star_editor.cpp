#include "coarsen/star_editor.h"

#include <algorithm>
#include <stdexcept>

#include "core/mesh_ops.h"
#include "core/predicates.h"

namespace gdmr {

StarEditor::StarEditor(Mesh& m) : mesh_(m), vtri_(m.num_vertices(), GDMR_NONE), removed_(m.num_vertices(), 0) {
  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    for (int i = 0; i < 3; ++i) vtri_[m.v(t, i)] = t;
  fresh_from_ = m.num_triangles();
}

StarEditor::Mark StarEditor::mark() {
  fresh_from_ = mesh_.num_triangles();
  return {mesh_.num_triangles(), tri_log_.size(), vert_log_.size()};
}

void StarEditor::commit() {
  tri_log_.clear();
  vert_log_.clear();
  fresh_from_ = mesh_.num_triangles();
}

// A triangle appended since the latest mark() needs no saving: rolling back to that mark (or an earlier one)
// truncates it away.
void StarEditor::save(uint32_t t) {
  if (t >= fresh_from_) return;
  SavedTriangle s;
  s.t = t;
  for (int i = 0; i < 3; ++i) {
    s.v[i] = mesh_.tri_v[3 * t + i];
    s.n[i] = mesh_.tri_n[3 * t + i];
    s.seg[i] = mesh_.tri_seg[3 * t + i];
  }
  s.region = mesh_.tri_region[t];
  tri_log_.push_back(s);
}

void StarEditor::rollback(const Mark& mark) {
  restored_.clear();
  while (tri_log_.size() > mark.tri_log) {
    const SavedTriangle& s = tri_log_.back();
    if (s.t < mark.triangles) {
      for (int i = 0; i < 3; ++i) {
        mesh_.tri_v[3 * s.t + i] = s.v[i];
        mesh_.tri_n[3 * s.t + i] = s.n[i];
        mesh_.tri_seg[3 * s.t + i] = s.seg[i];
      }
      mesh_.tri_region[s.t] = s.region;
      restored_.push_back(s.t);
    }
    tri_log_.pop_back();
  }
  mesh_.resize_triangles(mark.triangles);
  while (vert_log_.size() > mark.vert_log) {
    const SavedVertex& s = vert_log_.back();
    mesh_.points[s.v] = s.point;
    vtri_[s.v] = s.tri;
    removed_[s.v] = s.removed;
    vert_log_.pop_back();
  }
  // Every vertex an edit re-pointed belongs to a triangle the edit replaced, which is restored now.
  for (uint32_t t : restored_)
    if (alive_triangle(t))
      for (int i = 0; i < 3; ++i) vtri_[mesh_.v(t, i)] = t;
  fresh_from_ = mark.triangles;
}

void StarEditor::save_vertex(uint32_t v) { vert_log_.push_back({v, vtri_[v], removed_[v], mesh_.points[v]}); }

void StarEditor::kill(uint32_t t) {
  save(t);
  for (int i = 0; i < 3; ++i) mesh_.tri_v[3 * t + i] = GDMR_NONE;
}

void StarEditor::set_twin(uint32_t e, uint32_t twin, uint32_t seg) {
  save(GDMR_EDGE_TRI(e));
  if (twin != GDMR_NONE) save(GDMR_EDGE_TRI(twin));
  set_edge(mesh_, GDMR_EDGE_TRI(e), GDMR_EDGE_IDX(e), twin, seg);
}

bool StarEditor::star(uint32_t v, std::vector<uint32_t>& out) const {
  out.clear();
  const uint32_t start = vtri_[v];
  if (start == GDMR_NONE || removed_[v]) return false;
  uint32_t t = start, i = 0;
  while (mesh_.v(t, i) != v) ++i;
  do {
    out.push_back(t);
    if (out.size() > kMaxLink) return false;
    const uint32_t in = GDMR_EDGE_REF(t, (i + 2) % 3);  // the edge into v, shared with the next triangle CCW
    const uint32_t tw = mesh_.twin(in);
    if (mesh_.seg(in) != GDMR_NONE || tw == GDMR_NONE) return false;
    t = GDMR_EDGE_TRI(tw);
    i = GDMR_EDGE_IDX(tw);  // the twin runs v -> ..., so its origin is v
  } while (t != start);
  return true;
}

void StarEditor::build(const std::vector<uint32_t>& tris, const std::vector<Edge>& outer, uint32_t region) {
  const uint32_t first = mesh_.num_triangles();
  const uint32_t count = static_cast<uint32_t>(tris.size() / 3);
  for (uint32_t k = 0; k < count; ++k) {
    const uint32_t t = mesh_.add_triangle(tris[3 * k], tris[3 * k + 1], tris[3 * k + 2], region);
    for (int i = 0; i < 3; ++i) vtri_[tris[3 * k + i]] = t;
  }
  for (uint32_t t = first; t < first + count; ++t) {
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t a = mesh_.v(t, i), b = mesh_.v(t, (i + 1) % 3);
      if (mesh_.tri_n[3 * t + i] != GDMR_NONE) continue;  // stitched from its twin's side already
      bool done = false;
      for (const Edge& e : outer)
        if (e.a == a && e.b == b) {
          set_twin(GDMR_EDGE_REF(t, i), e.twin, e.seg);
          done = true;
          break;
        }
      for (uint32_t u = t + 1; u < first + count && !done; ++u)
        for (uint32_t j = 0; j < 3; ++j)
          if (mesh_.v(u, j) == b && mesh_.v(u, (j + 1) % 3) == a) {
            set_edge(mesh_, t, i, GDMR_EDGE_REF(u, j), GDMR_NONE);
            done = true;
            break;
          }
      if (!done) throw std::logic_error("StarEditor: a new triangle's edge has no twin");
    }
  }
}

bool StarEditor::remove_vertex(uint32_t v) {
  if (!star(v, ring_) || ring_.size() < 3) return false;
  // The link polygon, counter-clockwise: triangle (v, a, b) contributes its far edge a -> b.
  poly_.clear();
  outer_.clear();
  for (uint32_t t : ring_) {
    uint32_t i = 0;
    while (mesh_.v(t, i) != v) ++i;
    const uint32_t e = GDMR_EDGE_REF(t, (i + 1) % 3);
    poly_.push_back(mesh_.org(e));
    outer_.push_back({mesh_.org(e), mesh_.dst(e), mesh_.twin(e), mesh_.seg(e)});
  }
  // Ears whose circumcircle holds no other link vertex: the Delaunay triangulation of the link (the link of a
  // vertex of a Delaunay triangulation is made of Delaunay edges of the remaining points, so it has such ears).
  const auto& P = mesh_.points;
  tris_.clear();
  std::vector<uint32_t>& left = cavity_;  // scratch: the polygon still to triangulate
  left.assign(poly_.begin(), poly_.end());
  while (left.size() >= 3) {
    const size_t n = left.size();
    bool clipped = false;
    for (size_t j = 0; j < n && !clipped; ++j) {
      const uint32_t a = left[(j + n - 1) % n], b = left[j], c = left[(j + 1) % n];
      if (orient2d(P[a], P[b], P[c]) <= 0) continue;
      bool empty = true;
      for (uint32_t q : poly_)
        if (q != a && q != b && q != c && incircle(P[a], P[b], P[c], P[q]) > 0) {
          empty = false;
          break;
        }
      if (!empty) continue;
      tris_.insert(tris_.end(), {a, b, c});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(j));
      clipped = true;
    }
    if (!clipped) return false;
    if (left.size() == 2) break;
  }
  const uint32_t region = mesh_.tri_region[ring_[0]];
  save_vertex(v);
  for (uint32_t t : ring_) kill(t);
  build(tris_, outer_, region);
  vtri_[v] = GDMR_NONE;
  removed_[v] = 1;
  return true;
}

void StarEditor::place_vertex(uint32_t v, Vec2 p) {
  save_vertex(v);
  mesh_.points[v] = p;
}

bool StarEditor::insert_vertex(uint32_t v, uint32_t t, bool conforming) {
  const auto& P = mesh_.points;
  const Vec2 p = P[v];
  if (!alive_triangle(t)) return false;
  for (int i = 0; i < 3; ++i)
    if (orient2d(P[mesh_.v(t, i)], P[mesh_.v(t, (i + 1) % 3)], p) <= 0) return false;
  if (stamp_.size() < mesh_.num_triangles()) stamp_.resize(2 * size_t(mesh_.num_triangles()), 0);
  ++round_;
  cavity_.assign(1, t);
  stamp_[t] = round_;
  auto in_circle = [&](uint32_t u) { return incircle(P[mesh_.v(u, 0)], P[mesh_.v(u, 1)], P[mesh_.v(u, 2)], p) > 0; };
  for (size_t k = 0; k < cavity_.size(); ++k) {
    const uint32_t c = cavity_[k];
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t e = GDMR_EDGE_REF(c, i), tw = mesh_.twin(e);
      if (tw == GDMR_NONE || stamp_[GDMR_EDGE_TRI(tw)] == round_) continue;
      const uint32_t u = GDMR_EDGE_TRI(tw);
      if (!in_circle(u)) continue;
      if (mesh_.seg(e) != GDMR_NONE) {
        if (conforming) return false;  // p would sit inside a circumcircle beyond a subsegment
        continue;                      // a constrained edge: the cavity stops here
      }
      stamp_[u] = round_;
      cavity_.push_back(u);
      if (cavity_.size() > kMaxCavity) return false;
    }
  }
  outer_.clear();
  for (uint32_t c : cavity_)
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t e = GDMR_EDGE_REF(c, i), tw = mesh_.twin(e);
      const bool inside = tw != GDMR_NONE && stamp_[GDMR_EDGE_TRI(tw)] == round_;
      if (inside && mesh_.seg(e) != GDMR_NONE) return false;  // the cavity reached around a subsegment
      if (inside) continue;
      if (orient2d(P[mesh_.org(e)], P[mesh_.dst(e)], p) <= 0) return false;  // p must see every boundary edge
      outer_.push_back({mesh_.org(e), mesh_.dst(e), tw, mesh_.seg(e)});
    }
  tris_.clear();
  for (const Edge& e : outer_) tris_.insert(tris_.end(), {e.a, e.b, v});
  const uint32_t region = mesh_.tri_region[t];
  save_vertex(v);
  for (uint32_t c : cavity_) kill(c);
  build(tris_, outer_, region);
  removed_[v] = 0;
  return true;
}

void StarEditor::compact() {
  Mesh& m = mesh_;
  std::vector<uint32_t> vmap(m.num_vertices(), GDMR_NONE), tmap(m.num_triangles(), GDMR_NONE);
  uint32_t nv = 0, nt = 0;
  for (uint32_t v = 0; v < m.num_vertices(); ++v) {
    if (removed_[v]) continue;
    if (v < m.num_input_vertices && nv != v) throw std::logic_error("StarEditor: an input vertex was removed");
    m.points[nv] = m.points[v];
    m.vert_kind[nv] = m.vert_kind[v];
    vmap[v] = nv++;
  }
  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    if (alive_triangle(t)) tmap[t] = nt++;
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    const uint32_t to = tmap[t];
    if (to == GDMR_NONE) continue;
    for (int i = 0; i < 3; ++i) {
      const uint32_t n = m.tri_n[3 * t + i];
      m.tri_v[3 * to + i] = vmap[m.tri_v[3 * t + i]];
      m.tri_n[3 * to + i] = n == GDMR_NONE ? n : GDMR_EDGE_REF(tmap[GDMR_EDGE_TRI(n)], GDMR_EDGE_IDX(n));
      m.tri_seg[3 * to + i] = m.tri_seg[3 * t + i];
    }
    m.tri_region[to] = m.tri_region[t];
  }
  m.resize_vertices(nv);
  m.resize_triangles(nt);
  vtri_.assign(nv, GDMR_NONE);
  removed_.assign(nv, 0);
  for (uint32_t t = 0; t < nt; ++t)
    for (int i = 0; i < 3; ++i) vtri_[m.v(t, i)] = t;
  commit();
}

}  // namespace gdmr
