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
  uint key = g_work_flag.v[k];
  if (key == GDMR_NONE) return;
  uint t = e_tri(key);
  uint64_t want = (uint64_t(pc.epoch) << 32) | uint64_t(~key);
  /* Until t is known to be held by this key, and this entry is the one copy of the key that goes on (the queue may
   * hold an edge twice), another invocation may be rewriting t: its neighbour slots may hold anything, even
   * GDMR_NONE, so the twin is read only after both tests. The copy test stamps g_edge_claim, not g_tri_mark: a
   * triangle stamped in g_tri_mark must really be rewritten (the link pass trusts its g_forward entries). */
  if (g_flip_claim.v[t] != want || atomicExchange(g_edge_claim.v[key], pc.epoch) == pc.epoch) {
    g_work_flag.v[k] = GDMR_NONE;
    return;
  }
  uint u_ref = e_twin(key);
  uint u = e_tri(u_ref);
  if (g_flip_claim.v[u] != want) {
    g_work_flag.v[k] = GDMR_NONE;
    return;
  }
  g_tri_mark.v[t] = pc.epoch;
  g_tri_mark.v[u] = pc.epoch;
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
  g_forward.v[GDMR_EDGE_REF(t, (i + 1u) % 3u)] = GDMR_EDGE_REF(u, 1u);
  g_forward.v[GDMR_EDGE_REF(t, (i + 2u) % 3u)] = GDMR_EDGE_REF(t, 0u);
  g_forward.v[GDMR_EDGE_REF(u, (j + 1u) % 3u)] = GDMR_EDGE_REF(t, 1u);
  g_forward.v[GDMR_EDGE_REF(u, (j + 2u) % 3u)] = GDMR_EDGE_REF(u, 0u);
  atomicAdd(g_counters.v[GDMR_CNT_FLIPS], 1u);
  g_work_flag.v[k] = t;  /* flip_link needs the rewritten pair: t, and u across t's edge 2 */
}
