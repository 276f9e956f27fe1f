#include "backends/cpu/locate.h"

#include "core/geometry.h"
#include "core/predicates.h"

namespace gdmr {

Location locate_from(const Mesh& m, uint32_t start, Vec2 p) {
  const Vec2 q = (m.points[m.v(start, 0)] + m.points[m.v(start, 1)] + m.points[m.v(start, 2)]) * (1.0 / 3.0);
  uint32_t t = start;
  const uint32_t limit = 64 + 4 * m.num_triangles();
  for (uint32_t step = 0; step < limit; ++step) {
    int beyond[3], n_beyond = 0, zero = -1, nzero = 0;
    for (int i = 0; i < 3; ++i) {
      const Vec2 a = m.points[m.v(t, i)], b = m.points[m.v(t, (i + 1) % 3)];
      const int o = orient2d(a, b, p);
      if (o < 0) beyond[n_beyond++] = i;
      else if (o == 0) { zero = i; ++nzero; }
    }
    if (n_beyond == 0) {
      if (nzero == 0) return {Location::kInTriangle, t};
      if (nzero == 1) return {Location::kOnEdge, GDMR_EDGE_REF(t, static_cast<uint32_t>(zero))};
      return {Location::kOnVertex, t};
    }
    // Leave through the edge the line q->p crosses; fall back to any edge p lies beyond.
    int exit = beyond[0];
    for (int k = 0; k < n_beyond; ++k) {
      const int i = beyond[k];
      const Vec2 a = m.points[m.v(t, i)], b = m.points[m.v(t, (i + 1) % 3)];
      if (orient2d(q, p, a) <= 0 && orient2d(q, p, b) >= 0) {
        exit = i;
        break;
      }
    }
    const uint32_t e = GDMR_EDGE_REF(t, static_cast<uint32_t>(exit));
    if (m.seg(e) != GDMR_NONE || m.twin(e) == GDMR_NONE) return {Location::kBlocked, e};
    t = GDMR_EDGE_TRI(m.twin(e));
  }
  return {Location::kLost, GDMR_NONE};
}

void cavity(const Mesh& m, Vec2 p, const uint32_t* seeds, int num_seeds, std::vector<uint32_t>& out,
            std::vector<uint32_t>& encroached, std::vector<uint32_t>& stamp, uint32_t round, double lens,
            uint32_t bound) {
  const size_t begin = out.size();
  for (int s = 0; s < num_seeds; ++s) {
    if (stamp[seeds[s]] == round) continue;
    stamp[seeds[s]] = round;
    out.push_back(seeds[s]);
  }
  for (size_t k = begin; k < out.size(); ++k) {
    const uint32_t t = out[k];
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t e = GDMR_EDGE_REF(t, i);
      if (m.seg(e) != GDMR_NONE) {
        if (encroaches(m.points[m.org(e)], m.points[m.dst(e)], p, lens)) encroached.push_back(e);
        continue;
      }
      const uint32_t tw = m.twin(e);
      if (tw == GDMR_NONE) continue;
      const uint32_t u = GDMR_EDGE_TRI(tw);
      if (stamp[u] == round) continue;
      // Bounded as the GPU passes bound it (layout.h GDMR_MAX_FOOTPRINT), so every backend selects from the same
      // footprints: a long fan of skinny triangles (guitar's first iteration) has cavities past the bound.
      if (out.size() - begin >= bound) continue;
      if (incircle(m.points[m.v(u, 0)], m.points[m.v(u, 1)], m.points[m.v(u, 2)], p) > 0) {
        stamp[u] = round;
        out.push_back(u);
      }
    }
  }
}

void add_rings(const Mesh& m, uint32_t rings, size_t begin, std::vector<uint32_t>& out, std::vector<uint32_t>& stamp,
               uint32_t round) {
  size_t lo = begin;
  for (uint32_t r = 0; r < rings; ++r) {
    const size_t hi = out.size();
    for (size_t k = lo; k < hi; ++k)
      for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t tw = m.twin(GDMR_EDGE_REF(out[k], i));
        if (tw == GDMR_NONE) continue;
        const uint32_t u = GDMR_EDGE_TRI(tw);
        if (stamp[u] == round || out.size() - begin >= GDMR_MAX_FOOTPRINT) continue;
        stamp[u] = round;
        out.push_back(u);
      }
    lo = hi;
  }
}

}  // namespace gdmr
