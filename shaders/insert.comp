#version 460
#extension GL_GOOGLE_include_directive : require
/* Pass 3a: inserts each selected candidate (one invocation per winner; winners' footprints are disjoint).
 * Slots come from the host: winner w brings its new vertex id and its first new triangle, allocated in the same
 * order as the serial reference appends them, so both backends build identical arrays. Outer edges are linked
 * by insert_link.comp. Same rewrite as src/engine/backends/cpu/mesh_ops.cpp. */
#include "mesh.glsl"
#include "topology.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint w = gl_GlobalInvocationID.x;
  if (w >= pass_n()) return;
  GpuCandidate c = at_c(g_cands, at_u(g_winners, 4u * w).v[0]).v[0];
  uint p = at_u(g_winners, 4u * w + 1u).v[0], nt = at_u(g_winners, 4u * w + 2u).v[0];
  at_d2(g_points, p).v[0] = dvec2(c.px, c.py);
  if (c.loc == GDMR_LOC_IN_TRIANGLE) {
    uint t = c.where, t1 = nt, t2 = nt + 1u;
    Tri o = read_rotated(t, 0u);
    uint r = at_u(g_tri_region, t).v[0];
    at_u(g_vert_kind, p).v[0] = GDMR_VERT_FREE;
    at_u(g_tri_region, t1).v[0] = r;
    at_u(g_tri_region, t2).v[0] = r;
    set_tri(t, o.v0, o.v1, p);
    set_tri(t1, o.v1, o.v2, p);
    set_tri(t2, o.v2, o.v0, p);
    set_edge_raw(GDMR_EDGE_REF(t, 0u), o.n0, o.s0);
    set_edge_raw(GDMR_EDGE_REF(t1, 0u), o.n1, o.s1);
    set_edge_raw(GDMR_EDGE_REF(t2, 0u), o.n2, o.s2);
    link_inner(GDMR_EDGE_REF(t, 1u), GDMR_EDGE_REF(t1, 2u), GDMR_NONE);
    link_inner(GDMR_EDGE_REF(t1, 1u), GDMR_EDGE_REF(t2, 2u), GDMR_NONE);
    link_inner(GDMR_EDGE_REF(t2, 1u), GDMR_EDGE_REF(t, 2u), GDMR_NONE);
    at_u(g_forward, GDMR_EDGE_REF(t, 0u)).v[0] = GDMR_EDGE_REF(t, 0u);
    at_u(g_forward, GDMR_EDGE_REF(t, 1u)).v[0] = GDMR_EDGE_REF(t1, 0u);
    at_u(g_forward, GDMR_EDGE_REF(t, 2u)).v[0] = GDMR_EDGE_REF(t2, 0u);
    at_u(g_tri_mark, t).v[0] = pc.epoch;
    return;
  }
  /* On an edge: t = (a, b, c) with the split edge a->b as local edge 0; u = (b, a, d) across it, if any. */
  uint e = c.where;
  uint t = e_tri(e), i = e_idx(e), u_ref = e_twin(e);
  Tri o = read_rotated(t, i);
  uint seg = o.s0, t1 = nt;
  at_u(g_vert_kind, p).v[0] = seg == GDMR_NONE ? GDMR_VERT_FREE : seg;
  at_u(g_tri_region, t1).v[0] = at_u(g_tri_region, t).v[0];
  set_tri(t, o.v0, p, o.v2);
  set_tri(t1, p, o.v1, o.v2);
  set_edge_raw(GDMR_EDGE_REF(t, 2u), o.n2, o.s2);
  set_edge_raw(GDMR_EDGE_REF(t1, 1u), o.n1, o.s1);
  link_inner(GDMR_EDGE_REF(t, 1u), GDMR_EDGE_REF(t1, 2u), GDMR_NONE);
  at_u(g_forward, GDMR_EDGE_REF(t, (i + 1u) % 3u)).v[0] = GDMR_EDGE_REF(t1, 1u);
  at_u(g_forward, GDMR_EDGE_REF(t, (i + 2u) % 3u)).v[0] = GDMR_EDGE_REF(t, 2u);
  at_u(g_tri_mark, t).v[0] = pc.epoch;
  if (u_ref == GDMR_NONE) {
    set_edge_raw(GDMR_EDGE_REF(t, 0u), GDMR_NONE, seg);
    set_edge_raw(GDMR_EDGE_REF(t1, 0u), GDMR_NONE, seg);
    return;
  }
  uint u = e_tri(u_ref), j = e_idx(u_ref), u1 = nt + 1u;
  Tri q = read_rotated(u, j);
  at_u(g_tri_region, u1).v[0] = at_u(g_tri_region, u).v[0];
  set_tri(u, q.v0, p, q.v2);
  set_tri(u1, p, q.v1, q.v2);
  set_edge_raw(GDMR_EDGE_REF(u, 2u), q.n2, q.s2);
  set_edge_raw(GDMR_EDGE_REF(u1, 1u), q.n1, q.s1);
  link_inner(GDMR_EDGE_REF(u, 1u), GDMR_EDGE_REF(u1, 2u), GDMR_NONE);
  link_inner(GDMR_EDGE_REF(t, 0u), GDMR_EDGE_REF(u1, 0u), seg);
  link_inner(GDMR_EDGE_REF(t1, 0u), GDMR_EDGE_REF(u, 0u), seg);
  at_u(g_forward, GDMR_EDGE_REF(u, (j + 1u) % 3u)).v[0] = GDMR_EDGE_REF(u1, 1u);
  at_u(g_forward, GDMR_EDGE_REF(u, (j + 2u) % 3u)).v[0] = GDMR_EDGE_REF(u, 2u);
  at_u(g_tri_mark, u).v[0] = pc.epoch;
}
