#include "io/boundary_markers.h"

namespace gdmr {

namespace {

// The segment an edge lies on, seen from either side (a subsegment may carry the id on one side only).
uint32_t edge_segment(const Mesh& m, uint32_t ref) {
  const uint32_t s = m.seg(ref);
  if (s != GDMR_NONE) return s;
  const uint32_t tw = m.twin(ref);
  return tw == GDMR_NONE ? GDMR_NONE : m.seg(tw);
}

}  // namespace

int edge_marker(const Mesh& m, uint32_t ref) {
  const uint32_t s = edge_segment(m, ref);
  if (s < m.segments.size() && m.segments[s].marker != 0) return m.segments[s].marker;
  return m.twin(ref) == GDMR_NONE ? 1 : 0;
}

std::vector<int> vertex_markers(const Mesh& m, const Pslg* input) {
  const uint32_t nv = m.num_vertices();
  std::vector<int> mark(nv, 0);
  // 1. The input's own nonzero markers.
  if (input)
    for (uint32_t v = 0; v < m.num_input_vertices && v < input->point_markers.size(); ++v)
      mark[v] = input->point_markers[v];
  // 2. Segments with a nonzero marker: their Steiner points, then the input vertices ending them (first in input
  //    order wins, so the loop only fills markers still 0).
  //    (With -r the earlier run's Steiner points are input vertices that may lie inside a joined segment.)
  for (uint32_t v = 0; v < nv; ++v) {
    const uint32_t k = m.vert_kind[v];
    if (mark[v] == 0 && k != GDMR_VERT_INPUT && k != GDMR_VERT_FREE && k < m.segments.size())
      mark[v] = m.segments[k].marker;
  }
  for (const Segment& s : m.segments) {
    if (s.marker == 0) continue;
    if (s.a < nv && mark[s.a] == 0) mark[s.a] = s.marker;
    if (s.b < nv && mark[s.b] == 0) mark[s.b] = s.marker;
  }
  // 3. Vertices on the boundary of the mesh that are still 0.
  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t ref = GDMR_EDGE_REF(t, i);
      if (m.twin(ref) != GDMR_NONE) continue;
      if (mark[m.org(ref)] == 0) mark[m.org(ref)] = 1;
      if (mark[m.dst(ref)] == 0) mark[m.dst(ref)] = 1;
    }
  return mark;
}

}  // namespace gdmr
