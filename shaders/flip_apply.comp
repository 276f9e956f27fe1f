#version 460
#extension GL_GOOGLE_include_directive : require
/* Pass 4b: an edge that holds the claims of both its triangles flips: diagonal (a, b) becomes (c, d), the same
 * rewrite as src/engine/backends/cpu/mesh_ops.cpp flip_edge. Outer edges are linked by flip_link.comp.
 * Duplicate queue entries of one edge: the first to stamp the edge flips, the others stand down. */
#include "mesh.glsl"
#include "topology.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint k = gl_GlobalInvocationID.x;
  if (k >= pass_n()) return;
  uint key = at_u(g_work_flag, k).v[0];
  if (key == GDMR_NONE) return;
  uint t = e_tri(key);
  uint64_t want = (uint64_t(pc.epoch) << 32) | uint64_t(~key);
  /* Until t is known to be held by this key, and this entry is the one copy of the key that goes on (the queue may
   * hold an edge twice), another invocation may be rewriting t: its neighbour slots may hold anything, even
   * GDMR_NONE, so the twin is read only after both tests. The copy test stamps g_edge_claim, not g_tri_mark: a
   * triangle stamped in g_tri_mark must really be rewritten (the link pass trusts its g_forward entries). */
  if (at_u64(g_flip_claim, t).v[0] != want || atomicExchange(at_u(g_edge_claim, key).v[0], pc.epoch) == pc.epoch) {
    at_u(g_work_flag, k).v[0] = GDMR_NONE;
    return;
  }
  uint u_ref = e_twin(key);
  uint u = e_tri(u_ref);
  if (at_u64(g_flip_claim, u).v[0] != want) {
    at_u(g_work_flag, k).v[0] = GDMR_NONE;
    return;
  }
  at_u(g_tri_mark, t).v[0] = pc.epoch;
  at_u(g_tri_mark, u).v[0] = pc.epoch;
  uint i = e_idx(key), j = e_idx(u_ref);
  Tri o = read_rotated(t, i);  /* (a, b, c) */
  Tri q = read_rotated(u, j);  /* (b, a, d) */
  set_tri(t, o.v2, o.v0, q.v2);  /* (c, a, d) */
  set_tri(u, q.v2, o.v1, o.v2);  /* (d, b, c) */
  set_edge_raw(GDMR_EDGE_REF(t, 0u), o.n2, o.s2);
  set_edge_raw(GDMR_EDGE_REF(t, 1u), q.n1, q.s1);
  set_edge_raw(GDMR_EDGE_REF(u, 0u), q.n2, q.s2);
  set_edge_raw(GDMR_EDGE_REF(u, 1u), o.n1, o.s1);
  link_inner(GDMR_EDGE_REF(t, 2u), GDMR_EDGE_REF(u, 2u), GDMR_NONE);
  at_u(g_forward, GDMR_EDGE_REF(t, (i + 1u) % 3u)).v[0] = GDMR_EDGE_REF(u, 1u);
  at_u(g_forward, GDMR_EDGE_REF(t, (i + 2u) % 3u)).v[0] = GDMR_EDGE_REF(t, 0u);
  at_u(g_forward, GDMR_EDGE_REF(u, (j + 1u) % 3u)).v[0] = GDMR_EDGE_REF(t, 1u);
  at_u(g_forward, GDMR_EDGE_REF(u, (j + 2u) % 3u)).v[0] = GDMR_EDGE_REF(u, 0u);
  atomicAdd(at_u(g_counters, GDMR_CNT_FLIPS).v[0], 1u);
  at_u(g_work_flag, k).v[0] = t;  /* flip_link needs the rewritten pair: t, and u across t's edge 2 */
}
