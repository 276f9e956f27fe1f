/* Triangle rewrites shared by the insertion and flip passes. A rewrite happens in two dispatches:
 *   1. the owner of a conflict-free group of triangles rewrites them, leaving each outer edge's neighbour
 *      reference as it was (pointing at the neighbour's old edge), records where its own old edges went in
 *      g_forward, and stamps its old triangles with the epoch in g_tri_mark;
 *   2. link_outer_edge() then repairs each outer edge: if the neighbour was rewritten in the same epoch, its old
 *      edge moved and g_forward says where; otherwise the neighbour is untouched and gets pointed back at us.
 * Each slot is written by exactly one invocation in each dispatch, so no two invocations race. */

void set_tri(uint t, uint a, uint b, uint c) {
  at_u(g_tri_v, 3u * t).v[0] = a;
  at_u(g_tri_v, 3u * t + 1u).v[0] = b;
  at_u(g_tri_v, 3u * t + 2u).v[0] = c;
}
void set_edge_raw(uint e, uint twin, uint seg) {
  at_u(g_tri_n, e_slot(e)).v[0] = twin;
  at_u(g_tri_seg, e_slot(e)).v[0] = seg;
}
void link_inner(uint e, uint f, uint seg) {
  set_edge_raw(e, f, seg);
  set_edge_raw(f, e, seg);
}

void link_outer_edge(uint e) {
  uint r = at_u(g_tri_n, e_slot(e)).v[0];
  if (r == GDMR_NONE) return;
  if (at_u(g_tri_mark, e_tri(r)).v[0] == pc.epoch) at_u(g_tri_n, e_slot(e)).v[0] = at_u(g_forward, r).v[0];
  else at_u(g_tri_n, e_slot(r)).v[0] = e;
}

/* A triangle's vertices, neighbours and marks rotated so that local edge 0 is its edge i. */
struct Tri {
  uint v0, v1, v2, n0, n1, n2, s0, s1, s2;
};
Tri read_rotated(uint t, uint i) {
  Tri r;
  uint j1 = (i + 1u) % 3u, j2 = (i + 2u) % 3u;
  r.v0 = tv(t, i); r.v1 = tv(t, j1); r.v2 = tv(t, j2);
  r.n0 = at_u(g_tri_n, 3u * t + i).v[0]; r.n1 = at_u(g_tri_n, 3u * t + j1).v[0]; r.n2 = at_u(g_tri_n, 3u * t + j2).v[0];
  r.s0 = at_u(g_tri_seg, 3u * t + i).v[0]; r.s1 = at_u(g_tri_seg, 3u * t + j1).v[0]; r.s2 = at_u(g_tri_seg, 3u * t + j2).v[0];
  return r;
}
