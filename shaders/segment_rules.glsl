/* Split points and the small-angle exemption: the same rules as src/engine/refine/segment_rules.cpp. */

bool end_flag(uint s, uint v, uint bit_a, uint bit_b) {
  uint f = g_seg_flags.v[s];
  return (g_segments.v[3u * s] == v && (f & bit_a) != 0u) || (g_segments.v[3u * s + 1u] == v && (f & bit_b) != 0u);
}
bool small_end(uint s, uint v) { return end_flag(s, v, GDMR_SEG_SMALL_A, GDMR_SEG_SMALL_B); }

/* 2^round(log2 x) without transcendentals (GLSL has none for doubles): x = m 2^e with m in [0.5, 1). */
double pow2_nearest(double x) {
  int e;
  double m = frexp(x, e);
  return ldexp(1.0LF, m >= 0.70710678118654752LF ? e : e - 1);
}

/* refine/segment_rules.h acute_ends: does subsegment e meet another subsegment at its org / dst inside one of its
 * triangles (Triangle's "acute" end)? */
void acute_ends(uint e, out bool at_a, out bool at_b) {
  uint t = e_tri(e), i = e_idx(e);
  at_a = g_tri_seg.v[3u * t + (i + 2u) % 3u] != GDMR_NONE;
  at_b = g_tri_seg.v[3u * t + (i + 1u) % 3u] != GDMR_NONE;
  uint tw = e_twin(e);
  if (tw == GDMR_NONE) return;
  uint u = e_tri(tw), j = e_idx(tw);
  at_a = at_a || g_tri_seg.v[3u * u + (j + 1u) % 3u] != GDMR_NONE;
  at_b = at_b || g_tri_seg.v[3u * u + (j + 2u) % 3u] != GDMR_NONE;
}

/* Split point of subsegment edge e: a concentric shell from its acute end (dst when both), else the midpoint. */
dvec2 split_point(uint e) {
  uint a = e_org(e), b = e_dst(e);
  dvec2 pa = P(a), pb = P(b);
  if ((pc.flags & GDMR_PF_SHELLS) != 0u) {
    bool sa, sb;
    acute_ends(e, sa, sb);
    if (sa || sb) {
      dvec2 from = sb ? pb : pa, to = sb ? pa : pb;
      double len = sqrt(dist2(from, to));
      double d = pow2_nearest(0.5LF * len);
      precise dvec2 r = from + (to - from) * (d / len);  /* precise: no fma, as on the host (rules_math.h) */
      return r;
    }
  }
  precise dvec2 mid = (pa + pb) * 0.5LF;
  return mid;
}

bool exempt_small_angle(uint t, Shape sh) {
  uint e = 0u;
  double best = sh.l0;
  if (sh.l1 < best) { e = 1u; best = sh.l1; }
  if (sh.l2 < best) { e = 2u; }
  uint p = tv(t, e), q = tv(t, (e + 1u) % 3u);
  uint s1 = g_vert_kind.v[p], s2 = g_vert_kind.v[q];
  if (s1 >= pc.num_segments || s2 >= pc.num_segments || s1 == s2) return false;
  uint a1 = g_segments.v[3u * s1], b1 = g_segments.v[3u * s1 + 1u];
  uint a2 = g_segments.v[3u * s2], b2 = g_segments.v[3u * s2 + 1u];
  uint v = GDMR_NONE;
  if ((a1 == a2 || a1 == b2) && small_end(s1, a1) && small_end(s2, a1)) v = a1;
  else if ((b1 == a2 || b1 == b2) && small_end(s1, b1) && small_end(s2, b1)) v = b1;
  if (v == GDMR_NONE) return false;
  /* only a pair on one concentric shell around v (kShellTolerance in refine/segment_rules.h) */
  double d1 = sqrt(dist2(P(p), P(v))), d2 = sqrt(dist2(P(q), P(v)));
  return abs(d1 - d2) <= 1e-6LF * max(d1, d2);
}

/* May subsegment edge e be split (the -Y / -YY switches)? */
bool splittable(uint e) {
  if ((pc.flags & GDMR_PF_NO_SEGMENT) != 0u) return false;
  return !((pc.flags & GDMR_PF_NO_BOUNDARY) != 0u && e_twin(e) == GDMR_NONE);
}
