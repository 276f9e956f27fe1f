// Trial edits of a host mesh around free vertices, each undoable: the coarsening's tools (coarsen/coarsen.h).
//   remove_vertex(v)    the star of v replaced by the constrained Delaunay triangulation of its link polygon
//   insert_vertex(v, t) v's point put in by Bowyer-Watson from triangle t, which holds it strictly inside
// Both keep the mesh constrained Delaunay (exact predicates decide every choice). Every write to the triangle
// arrays is journaled, so rollback(mark) returns the mesh to the state it had at mark() bit for bit; edits
// append their triangles and leave dead ones behind (tri_v = GDMR_NONE) until compact() drops them and the
// removed vertices, keeping everything else in its order.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/mesh.h"

namespace gdmr {

class StarEditor {
 public:
  explicit StarEditor(Mesh& m);

  struct Mark {
    size_t triangles, tri_log, vert_log;
  };
  Mark mark();
  void rollback(const Mark& mark);  // to a mark taken since the last commit(); later marks become invalid
  void commit();                    // forgets the journal: nothing can be undone past here

  bool alive_vertex(uint32_t v) const { return !removed_[v]; }
  bool alive_triangle(uint32_t t) const { return mesh_.tri_v[3 * t] != GDMR_NONE; }
  // The triangles around v counter-clockwise, starting anywhere; false (out unspecified) where v lies on the
  // domain boundary or on a subsegment, or is not in the mesh.
  bool star(uint32_t v, std::vector<uint32_t>& out) const;
  // Removes v (a vertex with a closed star and no subsegment through it). False, with the mesh unchanged, when
  // no Delaunay ear triangulation of its link exists (degenerate links) or the link is longer than kMaxLink.
  bool remove_vertex(uint32_t v);
  // Moves the removed vertex v to p (journaled: rollback restores its old point and its removal).
  void place_vertex(uint32_t v, Vec2 p);
  // Inserts the (removed) vertex v at its point, which lies strictly inside triangle t. The cavity never crosses a
  // subsegment. False, with the mesh unchanged, when it would exceed kMaxCavity triangles, when p does not see the
  // whole cavity boundary, or (`conforming`, -D) when p lies inside the circumcircle of a triangle beyond a
  // subsegment, which would leave a triangle that is not Delaunay.
  bool insert_vertex(uint32_t v, uint32_t t, bool conforming);
  // Drops dead triangles and removed vertices; every other vertex and triangle keeps its order. Ends all trials.
  void compact();

  static constexpr size_t kMaxLink = 32, kMaxCavity = 64;

 private:
  struct SavedTriangle {
    uint32_t t, v[3], n[3], seg[3], region;
  };
  struct SavedVertex {
    uint32_t v, tri;
    uint8_t removed;
    Vec2 point;
  };
  struct Edge {  // a boundary edge of the region an edit replaces: a -> b, its outside twin and mark
    uint32_t a, b, twin, seg;
  };
  void save(uint32_t t);
  void save_vertex(uint32_t v);
  void kill(uint32_t t);
  void set_twin(uint32_t edge_ref, uint32_t twin_ref, uint32_t seg);
  // New triangles, one per (a, b, c), region `region`, stitched to each other along shared edges and to `outer`'s
  // twins along the replaced region's boundary.
  void build(const std::vector<uint32_t>& tris, const std::vector<Edge>& outer, uint32_t region);

  Mesh& mesh_;
  std::vector<uint32_t> vtri_;     // a live triangle of each vertex (GDMR_NONE: none uses it)
  std::vector<uint8_t> removed_;   // removed by an edit (and not inserted again)
  uint32_t fresh_from_ = 0;        // triangles from here on were appended since the latest mark()
  std::vector<SavedTriangle> tri_log_;
  std::vector<SavedVertex> vert_log_;
  // Scratch.
  std::vector<uint32_t> ring_, poly_, tris_, cavity_, stamp_, restored_;
  std::vector<Edge> outer_;
  uint32_t round_ = 0;
};

}  // namespace gdmr
