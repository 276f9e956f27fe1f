/* The Bowyer-Watson cavity of a point, grown breadth-first from its seed triangles without crossing subsegments,
 * bounded at GDMR_MAX_FOOTPRINT triangles (see layout.h for why truncation is safe). Same visiting order as the
 * host reference (src/engine/backends/cpu/locate.cpp), bounded alike, so footprints agree. */

uint g_fp[GDMR_MAX_FOOTPRINT];
uint g_fp_count;
uint g_encroached;  /* first splittable subsegment on the cavity's boundary that p encroaches, or GDMR_NONE */

bool fp_contains(uint t) {
  for (uint k = 0u; k < g_fp_count; ++k)
    if (g_fp[k] == t) return true;
  return false;
}

void fp_add(uint t) {
  if (g_fp_count < GDMR_MAX_FOOTPRINT && !fp_contains(t)) g_fp[g_fp_count++] = t;
}

/* lens: encroachment's lens (rules_math.h encroaches) for p: pc.lens, or 0 (the diametral circle) for the point
 * of a triangle that is too large (see classify_triangles.comp). */
void grow_cavity(dvec2 p, uint seed0, uint seed1, double lens) {
  g_fp_count = 0u;
  g_encroached = GDMR_NONE;
  fp_add(seed0);
  if (seed1 != GDMR_NONE) fp_add(seed1);
  for (uint k = 0u; k < g_fp_count; ++k) {
    uint t = g_fp[k];
    for (uint i = 0u; i < 3u; ++i) {
      uint e = GDMR_EDGE_REF(t, i);
      if (e_seg(e) != GDMR_NONE) {
        if (g_encroached == GDMR_NONE && splittable(e) && encroaches(P(e_org(e)), P(e_dst(e)), p, lens)) g_encroached = e;
        continue;
      }
      uint tw = e_twin(e);
      if (tw == GDMR_NONE) continue;
      uint u = e_tri(tw);
      if (fp_contains(u)) continue;
      if (g_fp_count < GDMR_MAX_FOOTPRINT && incircle(P(tv(u, 0u)), P(tv(u, 1u)), P(tv(u, 2u)), p) > 0)
        g_fp[g_fp_count++] = u;
    }
  }
}

/* The graded order's spacing (GDMR_GRADED_RINGS in layout.h): `rings` rings of neighbouring triangles appended to
 * the footprint, breadth-first, up to GDMR_MAX_FOOTPRINT. Mirrors add_rings in src/engine/backends/cpu/locate.cpp. */
void add_rings(uint rings) {
  uint lo = 0u;
  for (uint r = 0u; r < rings; ++r) {
    uint hi = g_fp_count;
    for (uint k = lo; k < hi; ++k)
      for (uint i = 0u; i < 3u; ++i) {
        uint tw = e_twin(GDMR_EDGE_REF(g_fp[k], i));
        if (tw != GDMR_NONE) fp_add(e_tri(tw));
      }
    lo = hi;
  }
}

/* Appends a candidate with the current footprint. */
void emit_candidate(dvec2 p, double priority, uint kind, uint loc, uint where_, uint source, uint segment) {
  uint idx = atomicAdd(at_u(g_counters, GDMR_CNT_CANDS).v[0], 1u);
  uint fpb = atomicAdd(at_u(g_counters, GDMR_CNT_FOOTPRINT).v[0], g_fp_count);
  if (idx >= pc.cand_capacity || fpb + g_fp_count > pc.fp_capacity) {
    atomicOr(at_u(g_counters, GDMR_CNT_OVERFLOW).v[0], 1u);
    return;
  }
  uint new_triangles = (loc == GDMR_LOC_ON_EDGE && e_twin(where_) == GDMR_NONE) ? 1u : 2u;
  at_c(g_cands, idx).v[0] = GpuCandidate(p.x, p.y, priority, kind, loc, where_, source, segment, fpb, g_fp_count, new_triangles);
  for (uint k = 0u; k < g_fp_count; ++k) at_u(g_footprint, fpb + k).v[0] = g_fp[k];
}

/* Whether splitting edge e at p keeps every new triangle counter-clockwise: a rounded split point of an edge only
 * a few ulps long may lie beyond an apex's line. Mirrors split_keeps_orientation in refine/segment_rules.cpp. */
bool split_keeps_orientation(uint e, dvec2 p) {
  dvec2 a = P(e_org(e)), b = P(e_dst(e)), c = P(e_apex(e));
  if (orient2d(a, p, c) <= 0 || orient2d(p, b, c) <= 0) return false;
  uint tw = e_twin(e);
  if (tw == GDMR_NONE) return true;
  dvec2 d = P(e_apex(tw));
  return orient2d(b, p, d) > 0 && orient2d(p, a, d) > 0;
}

/* A split candidate for subsegment e, at most one per subsegment per pass (whichever thread claims it first;
 * the candidate is the same whoever emits it, because it is built from the canonical edge reference). */
void emit_split(uint e) {
  if (!splittable(e)) return;
  uint key = e_canon(e);
  if (atomicExchange(at_u(g_edge_claim, key).v[0], pc.epoch) == pc.epoch) return;
  uint a = e_org(key), b = e_dst(key), s = e_seg(key);
  dvec2 p = split_point(key);
  if (p == P(a) || p == P(b)) return;  /* below floating-point resolution */
  if (!split_keeps_orientation(key, p)) return;  /* rounded too far off the edge */
  uint tw = e_twin(key);
  grow_cavity(p, e_tri(key), tw == GDMR_NONE ? GDMR_NONE : e_tri(tw), pc.lens);
  emit_candidate(p, dist2(P(a), P(b)), GDMR_CAND_SPLIT_SEGMENT, GDMR_LOC_ON_EDGE, key, key, s);
}
