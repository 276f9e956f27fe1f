#include "api/mesh_arrays.h"

#include "io/boundary_markers.h"
#include "io/vertex_attributes.h"

namespace gdmr {

namespace {

// The edge reference that speaks for a subsegment: the side with the smaller reference, or the only side that
// carries the segment id (the rule triangle_writer's .poly output uses, so both list the same subsegments).
bool is_subsegment_once(const Mesh& m, uint32_t ref) {
  if (m.seg(ref) == GDMR_NONE) return false;
  const uint32_t tw = m.twin(ref);
  return tw == GDMR_NONE || ref < tw || m.seg(tw) == GDMR_NONE;
}

}  // namespace

uint64_t count_subsegments(const Mesh& m) {
  uint64_t n = 0;
  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    for (uint32_t i = 0; i < 3; ++i) n += is_subsegment_once(m, GDMR_EDGE_REF(t, i));
  return n;
}

MeshArrays mesh_arrays(const Mesh& m, const Pslg* input, const Mesh* initial) {
  MeshArrays a;
  const uint32_t nv = m.num_vertices(), nt = m.num_triangles();
  a.num_input_vertices = m.num_input_vertices;
  a.vertices.resize(2 * size_t(nv));
  a.vertex_markers = vertex_markers(m, input);
  if (input && input->num_point_attrs > 0) {
    a.num_vertex_attributes = input->num_point_attrs;
    a.vertex_attributes = vertex_attributes(m, *input, initial);
  }
  for (uint32_t v = 0; v < nv; ++v) {
    a.vertices[2 * v] = m.points[v].x;
    a.vertices[2 * v + 1] = m.points[v].y;
  }
  a.triangles.assign(m.tri_v.begin(), m.tri_v.end());
  a.neighbours.resize(3 * size_t(nt));
  a.triangle_attributes.resize(nt);
  for (uint32_t t = 0; t < nt; ++t) {
    for (uint32_t j = 0; j < 3; ++j) {
      // Our edge i runs v[i] -> v[i+1], so the edge opposite vertex j is edge (j+1) % 3.
      const uint32_t tw = m.tri_n[3 * t + (j + 1) % 3];
      a.neighbours[3 * t + j] = tw == GDMR_NONE ? -1 : static_cast<int32_t>(GDMR_EDGE_TRI(tw));
    }
    const uint32_t r = m.tri_region[t];
    a.triangle_attributes[t] = r < m.regions.size() ? m.regions[r].attribute : 0.0;
  }
  for (uint32_t t = 0; t < nt; ++t)
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t ref = GDMR_EDGE_REF(t, i);
      if (!is_subsegment_once(m, ref)) continue;
      a.segments.push_back(m.org(ref));
      a.segments.push_back(m.dst(ref));
      a.segment_markers.push_back(edge_marker(m, ref));
    }
  return a;
}

}  // namespace gdmr
