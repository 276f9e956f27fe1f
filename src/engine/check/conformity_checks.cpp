#include "check/conformity_checks.h"

#include <algorithm>
#include <string>
#include <unordered_map>

#include "core/predicates.h"

namespace gdmr::checks {
namespace {

// Parameter of p along segment s (0 at a, 1 at b).
double param(const Mesh& m, Vec2 p, uint32_t s) {
  const Vec2 a = m.points[m.segments[s].a], b = m.points[m.segments[s].b];
  const Vec2 d = b - a;
  return dot(p - a, d) / dot(d, d);
}

void hole_range(const CheckContext& cx, uint32_t begin, uint32_t end, const std::vector<Hole>& hs,
                const std::vector<uint32_t>& order, const std::vector<double>& xs, Errors& err) {
  const Mesh& m = cx.m;
  for (uint32_t t = begin; t < end; ++t) {
    if (!cx.tri_ok[t]) continue;
    const Vec2 p[3] = {m.points[m.tri_v[3 * t]], m.points[m.tri_v[3 * t + 1]], m.points[m.tri_v[3 * t + 2]]};
    const double x0 = std::min({p[0].x, p[1].x, p[2].x}), x1 = std::max({p[0].x, p[1].x, p[2].x});
    const double y0 = std::min({p[0].y, p[1].y, p[2].y}), y1 = std::max({p[0].y, p[1].y, p[2].y});
    for (size_t k = std::lower_bound(xs.begin(), xs.end(), x0) - xs.begin(); k < xs.size() && xs[k] <= x1; ++k) {
      const Vec2 h = hs[order[k]].p;
      if (h.y < y0 || h.y > y1) continue;
      bool inside = true, on_segment_edge = false;
      for (uint32_t i = 0; i < 3 && inside; ++i) {
        const int o = orient2d(p[i], p[(i + 1) % 3], h);
        if (o < 0) inside = false;
        if (o == 0 && m.tri_seg[3 * t + i] != GDMR_NONE) on_segment_edge = true;
      }
      if (inside && !on_segment_edge)
        err.add(cx.tri_name(t) + " lies in a hole: it contains hole point " + std::to_string(order[k]) + " " +
                fmt_point(h));
    }
  }
}

}  // namespace

void check_segment_table(CheckContext& cx) {
  const Mesh& m = cx.m;
  const Pslg& p = *cx.opt.pslg;
  std::unordered_map<uint64_t, uint32_t> table;
  table.reserve(m.segments.size() * 2);
  auto key = [](uint32_t a, uint32_t b) { return (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b); };
  for (uint32_t s = 0; s < m.segments.size(); ++s) table.emplace(key(m.segments[s].a, m.segments[s].b), s);
  for (uint32_t k = 0; k < p.segments.size(); ++k) {
    const Segment& g = p.segments[k];
    if (g.a == g.b) continue;  // a zero-length input segment constrains nothing
    bool placed = true;
    for (uint32_t v : {g.a, g.b})
      if (v >= p.points.size() || v >= m.num_vertices() || !(p.points[v] == m.points[v])) {
        cx.error("pslg segment " + std::to_string(k) + ": its vertex " + std::to_string(v) +
                 " is not at the same id and place in the mesh");
        placed = false;
      }
    if (placed && !table.count(key(g.a, g.b)))
      cx.error("pslg segment " + std::to_string(k) + " (" + std::to_string(g.a) + " -> " + std::to_string(g.b) +
               ") is missing from the mesh's segment table");
  }
}

void check_segments_covered(CheckContext& cx) {
  const Mesh& m = cx.m;
  const uint32_t nt = m.num_triangles();
  const uint32_t nseg = static_cast<uint32_t>(m.segments.size());
  // Gather one directed edge per marked undirected edge (in parallel: few edges are marked, so each chunk's
  // list is short), then bucket them by segment with a counting sort, in triangle order as a serial scan would.
  auto take = [&](uint32_t t, uint32_t i) {
    const uint32_t s = m.tri_seg[3 * t + i];
    if (s >= nseg || !cx.ids_ok(t)) return false;
    const uint32_t n = m.tri_n[3 * t + i];
    return n == GDMR_NONE || GDMR_EDGE_REF(t, i) < n || GDMR_EDGE_TRI(n) >= nt;
  };
  std::vector<uint32_t> marked;
  cx.chunked<std::vector<uint32_t>>(
      nt, [] { return std::vector<uint32_t>{}; },
      [&](uint32_t begin, uint32_t end, std::vector<uint32_t>& out) {
        for (uint32_t t = begin; t < end; ++t)
          for (uint32_t i = 0; i < 3; ++i)
            if (take(t, i)) out.push_back(GDMR_EDGE_REF(t, i));
      },
      [&](std::vector<uint32_t>& part) { marked.insert(marked.end(), part.begin(), part.end()); });
  std::vector<uint32_t> start(static_cast<size_t>(nseg) + 1, 0);
  for (uint32_t e : marked) ++start[m.seg(e) + 1];
  for (uint32_t s = 0; s < nseg; ++s) start[s + 1] += start[s];
  std::vector<uint32_t> edges(start[nseg]);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint32_t e : marked) edges[fill[m.seg(e)]++] = e;
  }
  struct Piece {
    double t0;
    uint32_t from, to;
  };
  std::vector<Piece> chain;
  for (uint32_t s = 0; s < nseg; ++s) {
    const Segment& g = m.segments[s];
    if (m.points[g.a] == m.points[g.b]) continue;  // reported as degenerate already
    if (start[s] == start[s + 1]) {
      cx.error(cx.seg_name(s) + " is not covered: no mesh edge carries its id");
      continue;
    }
    chain.clear();
    bool bad = false;
    for (uint32_t k = start[s]; k < start[s + 1]; ++k) {
      uint32_t from = m.org(edges[k]), to = m.dst(edges[k]);
      double t0 = param(m, m.points[from], s), t1 = param(m, m.points[to], s);
      if (t1 < t0) {
        std::swap(from, to);
        std::swap(t0, t1);
      }
      if (!(t0 < t1)) {
        cx.error(cx.seg_name(s) + ": " + cx.edge_name(edges[k]) + " does not advance along the segment");
        bad = true;
        break;
      }
      chain.push_back({t0, from, to});
    }
    if (bad) continue;
    std::sort(chain.begin(), chain.end(), [](const Piece& x, const Piece& y) { return x.t0 < y.t0; });
    uint32_t cur = g.a;
    for (const Piece& p : chain) {
      if (p.from != cur) {
        cx.error(cx.seg_name(s) + " is not covered by one chain of marked edges: after vertex " +
                 std::to_string(cur) + " " + fmt_point(m.points[cur]) + " the next marked edge runs " +
                 std::to_string(p.from) + " -> " + std::to_string(p.to) + " (a gap, an unmarked edge, or an overlap)");
        bad = true;
        break;
      }
      cur = p.to;
    }
    if (!bad && cur != g.b)
      cx.error(cx.seg_name(s) + " is not covered: its chain of marked edges ends at vertex " + std::to_string(cur) +
               " " + fmt_point(m.points[cur]) + ", not at " + std::to_string(g.b));
  }
}

// Holes sorted by x let each triangle test only those under its bounding box. A hole point exactly on a segment
// edge is not "inside" (the segment bounds the hole there).
void check_holes(CheckContext& cx) {
  const std::vector<Hole>& hs = cx.opt.pslg->holes;
  if (hs.empty()) return;
  std::vector<uint32_t> order(hs.size());
  for (uint32_t k = 0; k < hs.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return hs[x].p.x < hs[y].p.x; });
  std::vector<double> xs(hs.size());
  for (size_t k = 0; k < order.size(); ++k) xs[k] = hs[order[k]].p.x;
  cx.chunked_errors(cx.m.num_triangles(), [&](uint32_t begin, uint32_t end, Errors& err) {
    hole_range(cx, begin, end, hs, order, xs, err);
  });
}

}  // namespace gdmr::checks
