// Point location and the bounded Bowyer-Watson cavity: shaders/locate.glsl and shaders/cavity.glsl (the straight
// walk and the breadth-first cavity of backends/cpu/locate.cpp, decision for decision), and the candidate emitters
// with the canonical-edge split de-duplication.
#pragma once
#include "backends/cuda/cuda_mesh.cuh"
#include "backends/cuda/cuda_predicates.cuh"
#include "backends/cuda/cuda_rules.cuh"

namespace gdmr::cuda {

enum : u32 { kLocInTriangle = 0u, kLocOnEdge = 1u, kLocOnVertex = 2u, kLocBlocked = 3u, kLocLost = 4u };

// Walks from the centroid of `start` towards p without crossing a subsegment or the boundary. Returns the kLoc*
// kind; `where` is the triangle, or the edge reference (on an edge / the subsegment hit).
__device__ inline u32 locate_from(const DeviceMesh& m, u32 start, double2 p, u32& where) {
  const double2 p0 = m.P(m.tv(start, 0u)), p1 = m.P(m.tv(start, 1u)), p2 = m.P(m.tv(start, 2u));
  const double2 q = make_double2((p0.x + p1.x + p2.x) * (1.0 / 3.0), (p0.y + p1.y + p2.y) * (1.0 / 3.0));
  u32 t = start;
  for (u32 step = 0u; step < GDMR_WALK_LIMIT; ++step) {
    int beyond0 = -1, beyond1 = -1, zero = -1, nzero = 0, nbeyond = 0;
    for (u32 i = 0u; i < 3u; ++i) {
      const int o = orient2d(m.P(m.tv(t, i)), m.P(m.tv(t, (i + 1u) % 3u)), p);
      if (o < 0) {
        if (nbeyond == 0) beyond0 = int(i);
        else beyond1 = int(i);
        ++nbeyond;
      } else if (o == 0) {
        zero = int(i);
        ++nzero;
      }
    }
    if (nbeyond == 0) {
      if (nzero == 0) {
        where = t;
        return kLocInTriangle;
      }
      if (nzero == 1) {
        where = GDMR_EDGE_REF(t, u32(zero));
        return kLocOnEdge;
      }
      where = t;
      return kLocOnVertex;
    }
    // Leave through the edge the line q->p crosses; fall back to the first edge p lies beyond.
    int exit_edge = beyond0;
    for (int k = 0; k < nbeyond; ++k) {
      const u32 i = u32(k == 0 ? beyond0 : beyond1);
      if (orient2d(q, p, m.P(m.tv(t, i))) <= 0 && orient2d(q, p, m.P(m.tv(t, (i + 1u) % 3u))) >= 0) {
        exit_edge = int(i);
        break;
      }
    }
    const u32 e = GDMR_EDGE_REF(t, u32(exit_edge));
    if (m.e_seg(e) != GDMR_NONE || m.e_twin(e) == GDMR_NONE) {
      where = e;
      return kLocBlocked;
    }
    t = DeviceMesh::e_tri(m.e_twin(e));
  }
  where = GDMR_NONE;
  return kLocLost;
}

// The cavity of one point, bounded at GDMR_MAX_FOOTPRINT triangles (layout.h says why truncation is safe), in the
// host reference's visiting order and bound, so footprints agree.
struct Cavity {
  u32 fp[GDMR_MAX_FOOTPRINT];
  u32 count = 0;
  u32 encroached = GDMR_NONE;  // first splittable subsegment on the boundary that p encroaches

  __device__ bool contains(u32 t) const {
    for (u32 k = 0u; k < count; ++k)
      if (fp[k] == t) return true;
    return false;
  }
  __device__ void add(u32 t) {
    if (count < GDMR_MAX_FOOTPRINT && !contains(t)) fp[count++] = t;
  }

  // lens: encroachment's lens for p (m.pc.lens, or 0 for the point of a triangle that is too large); bound: at
  // most this many triangles (the star search's GDMR_STAR_MAX_CAVITY + 1, as backends/cpu/locate.cpp's cavity).
  __device__ void grow(const DeviceMesh& m, double2 p, u32 seed0, u32 seed1, double lens,
                       u32 bound = GDMR_MAX_FOOTPRINT) {
    count = 0u;
    encroached = GDMR_NONE;
    add(seed0);
    if (seed1 != GDMR_NONE) add(seed1);
    for (u32 k = 0u; k < count; ++k) {
      const u32 t = fp[k];
      for (u32 i = 0u; i < 3u; ++i) {
        const u32 e = GDMR_EDGE_REF(t, i);
        if (m.e_seg(e) != GDMR_NONE) {
          if (encroached == GDMR_NONE && splittable(m, e) && encroaches(m.P(m.e_org(e)), m.P(m.e_dst(e)), p, lens))
            encroached = e;
          continue;
        }
        const u32 tw = m.e_twin(e);
        if (tw == GDMR_NONE) continue;
        const u32 u = DeviceMesh::e_tri(tw);
        if (contains(u)) continue;
        if (count < bound && incircle(m.P(m.tv(u, 0u)), m.P(m.tv(u, 1u)), m.P(m.tv(u, 2u)), p) > 0)
          fp[count++] = u;
      }
    }
  }

  // The graded order's spacing (GDMR_GRADED_RINGS): `rings` rings of neighbours appended breadth-first, up to
  // GDMR_MAX_FOOTPRINT, as add_rings in cavity.glsl and backends/cpu/locate.cpp.
  __device__ void add_rings(const DeviceMesh& m, u32 rings) {
    u32 lo = 0u;
    for (u32 r = 0u; r < rings; ++r) {
      const u32 hi = count;
      for (u32 k = lo; k < hi; ++k)
        for (u32 i = 0u; i < 3u; ++i) {
          const u32 tw = m.e_twin(GDMR_EDGE_REF(fp[k], i));
          if (tw != GDMR_NONE) add(DeviceMesh::e_tri(tw));
        }
      lo = hi;
    }
  }
};

// Appends a candidate with the cavity as its footprint; on a full pool it only flags the overflow (the host grows
// the pools and runs the pass again).
__device__ inline void emit_candidate(const DeviceMesh& m, const Cavity& cav, double2 p, double priority, u32 kind,
                                      u32 loc, u32 where, u32 source, u32 segment) {
  const u32 idx = atomicAdd(&m.counters[GDMR_CNT_CANDS], 1u);
  const u32 fpb = atomicAdd(&m.counters[GDMR_CNT_FOOTPRINT], cav.count);
  if (idx >= m.pc.cand_capacity || fpb + cav.count > m.pc.fp_capacity) {
    atomicOr(&m.counters[GDMR_CNT_OVERFLOW], 1u);
    return;
  }
  const u32 new_triangles = (loc == GDMR_LOC_ON_EDGE && m.e_twin(where) == GDMR_NONE) ? 1u : 2u;
  m.cands[idx] = DeviceCandidate{p.x, p.y, priority, kind, loc, where, source, segment, fpb, cav.count, new_triangles};
  for (u32 k = 0u; k < cav.count; ++k) m.footprint[fpb + k] = cav.fp[k];
}

// Whether splitting edge e at p keeps every new triangle counter-clockwise: a rounded split point of an edge only a
// few ulps long may lie beyond an apex's line. Mirrors split_keeps_orientation in refine/segment_rules.cpp.
__device__ inline bool split_keeps_orientation(const DeviceMesh& m, u32 e, double2 p) {
  const double2 a = m.P(m.e_org(e)), b = m.P(m.e_dst(e)), c = m.P(m.e_apex(e));
  if (orient2d(a, p, c) <= 0 || orient2d(p, b, c) <= 0) return false;
  const u32 tw = m.e_twin(e);
  if (tw == GDMR_NONE) return true;
  const double2 d = m.P(m.e_apex(tw));
  return orient2d(b, p, d) > 0 && orient2d(p, a, d) > 0;
}

// A split candidate for subsegment e, at most one per subsegment per pass: whichever thread first stamps the
// canonical edge with this pass's epoch emits it, and the candidate is the same whoever emits it, because it is
// built from the canonical edge reference only.
__device__ inline void emit_split(const DeviceMesh& m, Cavity& cav, u32 e) {
  if (!splittable(m, e)) return;
  const u32 key = m.e_canon(e);
  if (atomicExch(&m.edge_claim[key], m.pc.epoch) == m.pc.epoch) return;
  const u32 a = m.e_org(key), b = m.e_dst(key), s = m.e_seg(key);
  const double2 p = split_point(m, key);
  if (same_point(p, m.P(a)) || same_point(p, m.P(b))) return;  // below floating-point resolution
  if (!split_keeps_orientation(m, key, p)) return;                // rounded too far off the edge
  const u32 tw = m.e_twin(key);
  cav.grow(m, p, DeviceMesh::e_tri(key), tw == GDMR_NONE ? GDMR_NONE : DeviceMesh::e_tri(tw), m.pc.lens);
  emit_candidate(m, cav, p, dist2(m.P(a), m.P(b)), GDMR_CAND_SPLIT_SEGMENT, GDMR_LOC_ON_EDGE, key, key, s);
}

}  // namespace gdmr::cuda
