/* Split points and the small-angle exemption: the same rules as src/engine/refine/segment_rules.cpp, the mesh
 * lookups around the point math of rules_math.h (shell_split_point, midpoint, on_one_shell). */

bool end_flag(uint s, uint v, uint bit_a, uint bit_b) {
  uint f = at_u(g_seg_flags, s).v[0];
  return (at_u(g_segments, 3u * s).v[0] == v && (f & bit_a) != 0u) || (at_u(g_segments, 3u * s + 1u).v[0] == v && (f & bit_b) != 0u);
}
bool small_end(uint s, uint v) { return end_flag(s, v, GDMR_SEG_SMALL_A, GDMR_SEG_SMALL_B); }

/* refine/segment_rules.h acute_ends: does subsegment e meet another subsegment at its org / dst inside one of its
 * triangles (Triangle's "acute" end)? */
void acute_ends(uint e, out bool at_a, out bool at_b) {
  uint t = e_tri(e), i = e_idx(e);
  at_a = at_u(g_tri_seg, 3u * t + (i + 2u) % 3u).v[0] != GDMR_NONE;
  at_b = at_u(g_tri_seg, 3u * t + (i + 1u) % 3u).v[0] != GDMR_NONE;
  uint tw = e_twin(e);
  if (tw == GDMR_NONE) return;
  uint u = e_tri(tw), j = e_idx(tw);
  at_a = at_a || at_u(g_tri_seg, 3u * u + (j + 1u) % 3u).v[0] != GDMR_NONE;
  at_b = at_b || at_u(g_tri_seg, 3u * u + (j + 2u) % 3u).v[0] != GDMR_NONE;
}

/* Split point of subsegment edge e: a concentric shell from its acute end (dst when both), else the midpoint. */
dvec2 split_point(uint e) {
  uint a = e_org(e), b = e_dst(e);
  dvec2 pa = P(a), pb = P(b);
  if ((pc.flags & GDMR_PF_SHELLS) != 0u) {
    bool sa, sb;
    acute_ends(e, sa, sb);
    if (sa || sb) return sb ? shell_split_point(pb, pa) : shell_split_point(pa, pb);
  }
  return midpoint(pa, pb);
}

bool exempt_small_angle(uint t, Shape sh) {
  uint e = 0u;
  double best = sh.l0;
  if (sh.l1 < best) { e = 1u; best = sh.l1; }
  if (sh.l2 < best) { e = 2u; }
  uint p = tv(t, e), q = tv(t, (e + 1u) % 3u);
  uint s1 = at_u(g_vert_kind, p).v[0], s2 = at_u(g_vert_kind, q).v[0];
  if (s1 >= pc.num_segments || s2 >= pc.num_segments || s1 == s2) return false;
  uint a1 = at_u(g_segments, 3u * s1).v[0], b1 = at_u(g_segments, 3u * s1 + 1u).v[0];
  uint a2 = at_u(g_segments, 3u * s2).v[0], b2 = at_u(g_segments, 3u * s2 + 1u).v[0];
  uint v = GDMR_NONE;
  if ((a1 == a2 || a1 == b2) && small_end(s1, a1) && small_end(s2, a1)) v = a1;
  else if ((b1 == a2 || b1 == b2) && small_end(s1, b1) && small_end(s2, b1)) v = b1;
  if (v == GDMR_NONE) return false;
  return on_one_shell(P(p), P(q), P(v));  /* only a pair on one concentric shell around v */
}

/* May subsegment edge e be split (the -Y / -YY switches)? */
bool splittable(uint e) {
  if ((pc.flags & GDMR_PF_NO_SEGMENT) != 0u) return false;
  return !((pc.flags & GDMR_PF_NO_BOUNDARY) != 0u && e_twin(e) == GDMR_NONE);
}
