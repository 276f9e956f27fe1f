#include "triangulate/segment_chains.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/geometry.h"
#include "core/layout.h"

namespace gdmr {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// How far p is off the segment from a to b, in units of the allowed distance (half the checker's "lies on"
// tolerance: 1e-9 of the length plus a few ulps of the coordinates). Above 1: not on it. Covers both the
// distance from the line and lying beyond an end.
double deviation(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len = std::sqrt(dot(d, d));
  if (len == 0) return std::numeric_limits<double>::infinity();
  const double mag = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y)});
  const double tol = 0.5 * (1e-9 * len + 8 * kEps * mag);
  const Vec2 ap = p - a;
  const double off = std::fabs(cross(d, ap)) / len;
  const double along = dot(d, ap) / len;
  return std::max({off, -along, along - len}) / tol;
}

class Joiner {
 public:
  Joiner(std::span<const Vec2> points, const std::vector<Subsegment>& subs) : p_(points), subs_(subs) {
    const size_t nv = points.size();
    start_.assign(nv + 1, 0);
    for (const Subsegment& s : subs) {
      ++start_[s.a + 1];
      ++start_[s.b + 1];
    }
    for (size_t v = 0; v < nv; ++v) start_[v + 1] += start_[v];
    inc_.resize(start_[nv]);
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (uint32_t s = 0; s < subs.size(); ++s) {
      inc_[fill[subs[s].a]++] = s;
      inc_[fill[subs[s].b]++] = s;
    }
    out_.segment_of.assign(subs.size(), GDMR_NONE);
    out_.vert_kind.assign(nv, GDMR_VERT_FREE);
  }

  JoinedSegments run() {
    // Chains start at vertices that end segments; what is left afterwards are closed loops of vertices that all
    // continue a segment, which are opened at their first vertex.
    for (uint32_t v = 0; v + 1 < start_.size(); ++v)
      if (!continues(v))
        for (uint32_t k = start_[v]; k < start_[v + 1]; ++k)
          if (out_.segment_of[inc_[k]] == GDMR_NONE) walk(v, inc_[k]);
    for (uint32_t s = 0; s < subs_.size(); ++s)
      if (out_.segment_of[s] == GDMR_NONE) walk(subs_[s].a, s);
    return std::move(out_);
  }

 private:
  uint32_t other(uint32_t s, uint32_t v) const { return subs_[s].a == v ? subs_[s].b : subs_[s].a; }

  bool continues(uint32_t v) const {
    if (start_[v + 1] - start_[v] != 2) return false;
    const uint32_t s0 = inc_[start_[v]], s1 = inc_[start_[v] + 1];
    const uint32_t o0 = other(s0, v), o1 = other(s1, v);
    return subs_[s0].marker == subs_[s1].marker && o0 != o1 && deviation(p_[v], p_[o0], p_[o1]) <= 1;
  }

  // Follows the chain leaving v along subsegment s up to the next segment end (or back to v), then emits it.
  void walk(uint32_t v, uint32_t s) {
    std::vector<uint32_t> verts = {v}, chain;
    uint32_t cur = v;
    for (;;) {
      out_.segment_of[s] = 0;  // taken; the real id is set when the piece is emitted
      chain.push_back(s);
      const uint32_t next = other(s, cur);
      verts.push_back(next);
      if (next == v || !continues(next)) break;
      const uint32_t k = start_[next];
      const uint32_t s2 = inc_[k] == s ? inc_[k + 1] : inc_[k];
      if (out_.segment_of[s2] != GDMR_NONE) break;
      s = s2;
      cur = next;
    }
    emit(verts, chain);
  }

  // Cuts the chain verts[0..n] (subsegment chain[i] joins verts[i] and verts[i+1]) into straight pieces.
  void emit(const std::vector<uint32_t>& verts, const std::vector<uint32_t>& chain) {
    std::vector<std::pair<size_t, size_t>> todo = {{0, verts.size() - 1}};
    std::vector<std::pair<size_t, size_t>> pieces;
    while (!todo.empty()) {
      const auto [lo, hi] = todo.back();
      todo.pop_back();
      size_t worst = lo;
      double worst_dev = 1;
      const bool closed = verts[lo] == verts[hi];
      for (size_t i = lo + 1; i < hi; ++i) {
        const double d = closed ? dist2(p_[verts[i]], p_[verts[lo]]) : deviation(p_[verts[i]], p_[verts[lo]], p_[verts[hi]]);
        if (d > worst_dev || (closed && worst == lo)) {
          worst = i;
          worst_dev = d;
        }
      }
      if (worst == lo) {
        pieces.push_back({lo, hi});
      } else {
        todo.push_back({worst, hi});
        todo.push_back({lo, worst});
      }
    }
    std::sort(pieces.begin(), pieces.end());
    for (const auto& [lo, hi] : pieces) {
      const uint32_t id = static_cast<uint32_t>(out_.segments.size());
      out_.segments.push_back(Segment{verts[lo], verts[hi], subs_[chain[lo]].marker});
      SourceLine line = subs_[chain[lo]].line;
      for (size_t i = lo; i < hi; ++i) {
        out_.segment_of[chain[i]] = id;
        if (line.line == 0 && subs_[chain[i]].line.line > 0) line = subs_[chain[i]].line;
        if (i > lo) out_.vert_kind[verts[i]] = id;
      }
      out_.lines.push_back(line);
      out_.vert_kind[verts[lo]] = GDMR_VERT_INPUT;
      out_.vert_kind[verts[hi]] = GDMR_VERT_INPUT;
    }
  }

  std::span<const Vec2> p_;
  const std::vector<Subsegment>& subs_;
  std::vector<uint32_t> start_, inc_;
  JoinedSegments out_;
};

}  // namespace

JoinedSegments join_subsegments(std::span<const Vec2> points, const std::vector<Subsegment>& subs) {
  return Joiner(points, subs).run();
}

}  // namespace gdmr
