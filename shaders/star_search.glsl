/* The star search's glue (rules_math.h, "Star search"): each candidate point located from the poor triangle, its
 * cavity grown and the star over the cavity's boundary scored. Mirrors star_of and star_search in
 * src/engine/backends/cpu/cpu_backend.cpp decision for decision, so every backend picks the same point. */

/* The star of x placed from poor triangle t; false when x cannot be placed there (beyond or on a subsegment,
 * encroaching a splittable one, a cavity past GDMR_STAR_MAX_CAVITY, or a star turned inside out). The cavity is
 * grown as cavity.glsl's grow_cavity grows it (same visiting order), into an array of its own. */
bool star_of(uint t, dvec2 x, out StarScore s) {
  s = star_begin();
  uint where_;
  uint kind = locate_from(t, x, where_);
  uint fp[GDMR_STAR_MAX_CAVITY];
  uint n = 0u;
  if (kind == LOC_ON_EDGE && e_seg(where_) == GDMR_NONE) {
    fp[n++] = e_tri(where_);
    uint other = e_tri(e_twin(where_));
    if (other != fp[0]) fp[n++] = other;
  } else if (kind == LOC_IN_TRIANGLE) {
    fp[n++] = where_;
  } else {
    return false;
  }
  for (uint k = 0u; k < n; ++k) {
    uint c = fp[k];
    for (uint i = 0u; i < 3u; ++i) {
      uint e = GDMR_EDGE_REF(c, i);
      if (e_seg(e) != GDMR_NONE) {
        if (splittable(e) && encroaches(P(e_org(e)), P(e_dst(e)), x, pc.lens)) return false;
        continue;
      }
      uint tw = e_twin(e);
      if (tw == GDMR_NONE) continue;
      uint u = e_tri(tw);
      bool seen = false;
      for (uint j = 0u; j < n; ++j) seen = seen || fp[j] == u;
      if (seen) continue;
      if (incircle(P(tv(u, 0u)), P(tv(u, 1u)), P(tv(u, 2u)), x) > 0) {
        if (n == GDMR_STAR_MAX_CAVITY) return false;
        fp[n++] = u;
      }
    }
  }
  for (uint k = 0u; k < n; ++k)
    for (uint i = 0u; i < 3u; ++i) {
      uint e = GDMR_EDGE_REF(fp[k], i);
      uint tw = e_twin(e);
      if (e_seg(e) == GDMR_NONE && tw != GDMR_NONE) {
        bool inside = false;
        for (uint j = 0u; j < n; ++j) inside = inside || fp[j] == e_tri(tw);
        if (inside) continue;
      }
      s = star_edge(s, P(e_org(e)), P(e_dst(e)), x, pc.ratio_bound2);
    }
  return s.ok != 0;
}

/* The off-centre `base` of poor triangle t (shape sh) unless a candidate's star is better. One loop and one call
 * of star_of (n = -1: the off-centre, which ends the search when its star is good), so the shader inlines the
 * cavity walk once. */
dvec2 star_search(uint t, dvec2 base, Shape sh) {
  double short2 = shortest2(sh);
  StarScore best = star_begin();
  bool have = false;
  dvec2 point = base;
  dvec2 a = P(tv(t, 0u)), b = P(tv(t, 1u)), c = P(tv(t, 2u));
  for (int n = -1; n < GDMR_STAR_CANDIDATES; ++n) {
    if (n == GDMR_STAR_SHIFTS) continue; /* the off-centre, tried first */
    dvec2 x = n < 0 ? base : star_candidate(a, b, c, base, n);
    StarScore sc;
    bool placed = star_of(t, x, sc);
    if (n < 0 && placed && star_good(sc, pc.ratio_bound2, short2)) return base;
    if (placed && (!have || star_better(sc, best, short2))) {
      best = sc;
      point = x;
      have = true;
    }
  }
  return point;
}
