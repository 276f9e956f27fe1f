#include "refine/segment_rules.h"

#include <cmath>

#include "core/geometry.h"
#include "core/predicates.h"

namespace gdmr {
namespace {

// Angle in degrees between two segments leaving the shared vertex v towards p and q.
double angle_at(Vec2 v, Vec2 p, Vec2 q) {
  const Vec2 a = p - v, b = q - v;
  return std::atan2(std::fabs(cross(a, b)), dot(a, b)) * 57.29577951308232;
}

// Does input segment s have endpoint v flagged with `bit_a` (endpoint a) / `bit_b` (endpoint b)?
bool end_flag(const Mesh& m, const std::vector<uint32_t>& flags, uint32_t s, uint32_t v, uint32_t bit_a, uint32_t bit_b) {
  const Segment& g = m.segments[s];
  return (g.a == v && (flags[s] & bit_a)) || (g.b == v && (flags[s] & bit_b));
}
bool small_end(const Mesh& m, const std::vector<uint32_t>& flags, uint32_t s, uint32_t v) {
  return end_flag(m, flags, s, v, GDMR_SEG_SMALL_A, GDMR_SEG_SMALL_B);
}

}  // namespace


std::vector<uint32_t> small_angle_flags(const Mesh& m, double threshold_deg) {
  std::vector<uint32_t> flags(m.segments.size(), 0);
  // Segments incident to each vertex (CSR), then every pair at a vertex.
  std::vector<uint32_t> start(m.points.size() + 1, 0), inc;
  for (const Segment& g : m.segments) {
    ++start[g.a + 1];
    ++start[g.b + 1];
  }
  for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  inc.resize(start.back());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (uint32_t s = 0; s < m.segments.size(); ++s) {
    inc[fill[m.segments[s].a]++] = s;
    inc[fill[m.segments[s].b]++] = s;
  }
  for (uint32_t v = 0; v < m.points.size(); ++v) {
    for (uint32_t i = start[v]; i < start[v + 1]; ++i) {
      for (uint32_t j = i + 1; j < start[v + 1]; ++j) {
        const Segment &s1 = m.segments[inc[i]], &s2 = m.segments[inc[j]];
        const uint32_t o1 = s1.a == v ? s1.b : s1.a, o2 = s2.a == v ? s2.b : s2.a;
        flags[inc[i]] |= s1.a == v ? GDMR_SEG_SHARED_A : GDMR_SEG_SHARED_B;
        flags[inc[j]] |= s2.a == v ? GDMR_SEG_SHARED_A : GDMR_SEG_SHARED_B;
        if (angle_at(m.points[v], m.points[o1], m.points[o2]) >= threshold_deg) continue;
        flags[inc[i]] |= s1.a == v ? GDMR_SEG_SMALL_A : GDMR_SEG_SMALL_B;
        flags[inc[j]] |= s2.a == v ? GDMR_SEG_SMALL_A : GDMR_SEG_SMALL_B;
      }
    }
  }
  return flags;
}

void acute_ends(const Mesh& m, uint32_t e, bool& at_a, bool& at_b) {
  const uint32_t t = GDMR_EDGE_TRI(e), i = GDMR_EDGE_IDX(e);
  at_a = m.tri_seg[3 * t + (i + 2) % 3] != GDMR_NONE;  // the edge into org
  at_b = m.tri_seg[3 * t + (i + 1) % 3] != GDMR_NONE;  // the edge out of dst
  const uint32_t tw = m.twin(e);
  if (tw == GDMR_NONE) return;
  const uint32_t u = GDMR_EDGE_TRI(tw), j = GDMR_EDGE_IDX(tw);  // runs dst -> org
  at_a = at_a || m.tri_seg[3 * u + (j + 1) % 3] != GDMR_NONE;
  at_b = at_b || m.tri_seg[3 * u + (j + 2) % 3] != GDMR_NONE;
}

Vec2 split_point(const Mesh& m, bool shells, uint32_t e) {
  const uint32_t a = m.org(e), b = m.dst(e);
  const Vec2 pa = m.points[a], pb = m.points[b];
  if (shells) {
    bool sa = false, sb = false;
    acute_ends(m, e, sa, sb);
    if (sa || sb) {
      return sb ? shell_split_point(pb, pa) : shell_split_point(pa, pb);  // core/rules_math.h
    }
  }
  return midpoint(pa, pb);
}

bool split_keeps_orientation(const Mesh& m, uint32_t e, Vec2 p) {
  const Vec2 a = m.points[m.org(e)], b = m.points[m.dst(e)], c = m.points[m.apex(e)];
  if (orient2d(a, p, c) <= 0 || orient2d(p, b, c) <= 0) return false;
  const uint32_t tw = m.twin(e);
  if (tw == GDMR_NONE) return true;
  const Vec2 d = m.points[m.apex(tw)];
  return orient2d(b, p, d) > 0 && orient2d(p, a, d) > 0;
}

bool exempt_small_angle(const Mesh& m, const std::vector<uint32_t>& flags, uint32_t t) {
  const TriangleShape sh = shape(m.points[m.v(t, 0)], m.points[m.v(t, 1)], m.points[m.v(t, 2)]);
  int e = 0;
  for (int k = 1; k < 3; ++k)
    if (sh.l2[k] < sh.l2[e]) e = k;
  const uint32_t p = m.v(t, e), q = m.v(t, (e + 1) % 3);
  const uint32_t s1 = m.vert_kind[p], s2 = m.vert_kind[q];
  if (s1 >= m.segments.size() || s2 >= m.segments.size() || s1 == s2) return false;
  const Segment &g1 = m.segments[s1], &g2 = m.segments[s2];
  for (uint32_t v : {g1.a, g1.b}) {
    if (!((v == g2.a || v == g2.b) && small_end(m, flags, s1, v) && small_end(m, flags, s2, v))) continue;
    // Only a pair on one concentric shell around v (equidistant from it, as shell splits leave them) makes the
    // triangle unfixable; anything else can still be improved.
    return on_one_shell(m.points[p], m.points[q], m.points[v]);
  }
  return false;
}

}  // namespace gdmr
