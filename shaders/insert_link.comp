#version 460
#extension GL_GOOGLE_include_directive : require
/* Pass 3b: links the outer edges of every winner's new triangles to their neighbours (see topology.glsl) and
 * queues the edges that may have become non-Delaunay for the flip passes. One invocation per winner. */
#include "mesh.glsl"
#include "topology.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint w = gl_GlobalInvocationID.x;
  if (w >= pass_n()) return;
  GpuCandidate c = at_c(g_cands, at_u(g_winners, 4u * w).v[0]).v[0];
  uint nt = at_u(g_winners, 4u * w + 2u).v[0];
  if (c.loc == GDMR_LOC_IN_TRIANGLE) {
    uint t = c.where;
    uint outer[3] = uint[3](GDMR_EDGE_REF(t, 0u), GDMR_EDGE_REF(nt, 0u), GDMR_EDGE_REF(nt + 1u, 0u));
    for (uint k = 0u; k < 3u; ++k) {
      link_outer_edge(outer[k]);
      work_push(outer[k]);
    }
    return;
  }
  uint t = e_tri(c.where), t1 = nt;
  bool has_u = at_u(g_tri_n, 3u * t).v[0] != GDMR_NONE;  /* edge 0 of t is now a->p, twin of u1's p->a */
  link_outer_edge(GDMR_EDGE_REF(t, 2u));
  link_outer_edge(GDMR_EDGE_REF(t1, 1u));
  work_push(GDMR_EDGE_REF(t, 2u));
  work_push(GDMR_EDGE_REF(t1, 1u));
  work_push(GDMR_EDGE_REF(t, 0u));
  work_push(GDMR_EDGE_REF(t1, 0u));
  if (!has_u) return;
  uint u = e_tri(at_u(g_tri_n, 3u * t1).v[0]), u1 = nt + 1u;  /* t1's p->b is twinned with u's b->p */
  link_outer_edge(GDMR_EDGE_REF(u, 2u));
  link_outer_edge(GDMR_EDGE_REF(u1, 1u));
  work_push(GDMR_EDGE_REF(u, 2u));
  work_push(GDMR_EDGE_REF(u1, 1u));
}
