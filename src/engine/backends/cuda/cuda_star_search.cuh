// The star search's glue (core/rules_math.h, "Star search"): shaders/star_search.glsl, and star_of / star_search
// in backends/cpu/cpu_backend.cpp, decision for decision, so every backend picks the same point. Each candidate
// is located from the poor triangle, its cavity grown and the star over the cavity's boundary scored.
#pragma once
#include "backends/cuda/cuda_locate.cuh"

namespace gdmr::cuda {

// The star of x placed from poor triangle t; false when x cannot be placed there (beyond or on a subsegment,
// encroaching a splittable one, a cavity past GDMR_STAR_MAX_CAVITY, or a star turned inside out). The cavity is
// grown by Cavity::grow bounded at one more than GDMR_STAR_MAX_CAVITY, as the serial reference grows it.
__device__ inline bool star_of(const DeviceMesh& m, u32 t, double2 x, StarScore& s) {
  s = star_begin();
  u32 where = GDMR_NONE;
  const u32 kind = locate_from(m, t, x, where);
  Cavity cav;
  if (kind == kLocOnEdge && m.e_seg(where) == GDMR_NONE)
    cav.grow(m, x, DeviceMesh::e_tri(where), DeviceMesh::e_tri(m.e_twin(where)), m.pc.lens, GDMR_STAR_MAX_CAVITY + 1u);
  else if (kind == kLocInTriangle)
    cav.grow(m, x, where, GDMR_NONE, m.pc.lens, GDMR_STAR_MAX_CAVITY + 1u);
  else
    return false;
  if (cav.count > GDMR_STAR_MAX_CAVITY || cav.encroached != GDMR_NONE) return false;
  for (u32 k = 0u; k < cav.count; ++k)
    for (u32 i = 0u; i < 3u; ++i) {
      const u32 e = GDMR_EDGE_REF(cav.fp[k], i), tw = m.e_twin(e);
      if (m.e_seg(e) == GDMR_NONE && tw != GDMR_NONE && cav.contains(DeviceMesh::e_tri(tw))) continue;
      s = star_edge(s, m.P(m.e_org(e)), m.P(m.e_dst(e)), x, m.pc.ratio_bound2);
    }
  return s.ok != 0;
}

// The off-centre `base` of poor triangle t (shape sh) unless a candidate's star is better; n = -1 is the
// off-centre, which ends the search when its star is good.
__device__ inline double2 star_search(const DeviceMesh& m, u32 t, double2 base, Shape sh) {
  const double short2 = shortest2(sh);
  StarScore best = star_begin();
  bool have = false;
  double2 point = base;
  const double2 a = m.P(m.tv(t, 0u)), b = m.P(m.tv(t, 1u)), c = m.P(m.tv(t, 2u));
  for (int n = -1; n < GDMR_STAR_CANDIDATES; ++n) {
    if (n == GDMR_STAR_SHIFTS) continue;  // the off-centre, tried first
    const double2 x = n < 0 ? base : star_candidate(a, b, c, base, n);
    StarScore sc;
    const bool placed = star_of(m, t, x, sc);
    if (n < 0 && placed && star_good(sc, m.pc.ratio_bound2, short2)) return base;
    if (placed && (!have || star_better(sc, best, short2))) {
      best = sc;
      point = x;
      have = true;
    }
  }
  return point;
}

}  // namespace gdmr::cuda
