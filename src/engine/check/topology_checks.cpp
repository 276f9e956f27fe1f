#include "check/topology_checks.h"

#include <string>

#include "core/predicates.h"

namespace gdmr::checks {
namespace {

// Triangles [begin, end): validity into cx.tri_ok (these indices only); the valid ones measured by `quality`.
void triangle_range(CheckContext& cx, const QualityChecks& quality, uint32_t begin, uint32_t end,
                    TriangleMeasures& measures, Errors& err) {
  const Mesh& m = cx.m;
  const uint32_t nv = m.num_vertices();
  std::vector<uint32_t> su, sv;  // the exemption's scratch
  for (uint32_t t = begin; t < end; ++t) {
    const uint32_t a = m.tri_v[3 * t], b = m.tri_v[3 * t + 1], c = m.tri_v[3 * t + 2];
    if (a >= nv || b >= nv || c >= nv) {
      err.add(cx.tri_name(t) + ": vertex id out of range (" + std::to_string(nv) + " vertices)");
      continue;
    }
    const Vec2 pa = m.points[a], pb = m.points[b], pc = m.points[c];
    const int o = orient2d(pa, pb, pc);
    if (o < 0) {
      err.add(cx.tri_name(t) + ": clockwise (orient2d < 0)");
      continue;
    }
    if (o == 0) {
      err.add(cx.tri_name(t) + ": degenerate (its vertices are collinear" +
              std::string(a == b || b == c || c == a ? " or repeated" : "") + ")");
      continue;
    }
    cx.tri_ok[t] = 1;
    quality.measure(t, pa, pb, pc, measures, err, su, sv);
  }
}

void segment_edge_on_segment(const CheckContext& cx, uint32_t e, uint32_t s, Errors& err) {
  const Mesh& m = cx.m;
  for (uint32_t v : {m.org(e), m.dst(e)})
    if (!cx.on_segment(m.points[v], s))
      err.add(cx.edge_name(e) + ": marked as " + cx.seg_name(s) + " but vertex " + std::to_string(v) + " " +
              fmt_point(m.points[v]) + " is not on it");
}

// The edges of triangles [begin, end). Reads tri_ok of any triangle (check_triangles has finished).
void edge_range(const CheckContext& cx, uint32_t begin, uint32_t end, Errors& err) {
  const Mesh& m = cx.m;
  const CheckOptions& opt = cx.opt;
  const uint32_t nt = m.num_triangles();
  const uint32_t nseg = static_cast<uint32_t>(m.segments.size());
  for (uint32_t t = begin; t < end; ++t) {
    const bool t_ids = cx.ids_ok(t);
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t e = GDMR_EDGE_REF(t, i);
      const uint32_t n = m.tri_n[3 * t + i];
      const uint32_t s = m.tri_seg[3 * t + i];
      // Built only when something is wrong: formatting a name for each of millions of edges would dominate.
      auto name = [&] { return cx.edge_name(e); };
      if (s != GDMR_NONE && s >= nseg) {
        err.add(name() + ": tri_seg " + std::to_string(s) + " is not a segment id (" + std::to_string(nseg) +
                " segments)");
        continue;
      }
      if (n == GDMR_NONE) {
        if (opt.boundary_must_be_segment && s == GDMR_NONE)
          err.add(name() + ": boundary edge (no neighbour) that lies on no segment");
        if (s != GDMR_NONE && t_ids) segment_edge_on_segment(cx, e, s, err);
        continue;
      }
      const uint32_t u = GDMR_EDGE_TRI(n), j = GDMR_EDGE_IDX(n);
      if (j == 3 || u >= nt) {
        err.add(name() + ": neighbour reference " + std::to_string(n) + " names no edge (triangle " +
                std::to_string(u) + " edge " + std::to_string(j) + ")");
        continue;
      }
      if (u == t) {
        err.add(name() + ": its neighbour is its own triangle");
        continue;
      }
      const uint32_t back = m.tri_n[3 * u + j];
      if (back != e) {
        err.add(name() + ": neighbour link not symmetric: it names edge " + std::to_string(j) + " of triangle " +
                std::to_string(u) + ", whose neighbour is " +
                (back == GDMR_NONE ? std::string("none")
                                   : "edge " + std::to_string(GDMR_EDGE_IDX(back)) + " of triangle " +
                                         std::to_string(GDMR_EDGE_TRI(back))));
        continue;
      }
      if (n < e) continue;  // a symmetric pair is checked once, from its smaller reference
      if (!t_ids || !cx.ids_ok(u)) continue;
      if (m.org(n) != m.dst(e) || m.dst(n) != m.org(e)) {
        err.add(name() + ": its twin " + cx.edge_name(n) + " does not join the same two vertices in reverse");
        continue;
      }
      if (m.tri_seg[3 * u + j] != s) {
        const uint32_t s2 = m.tri_seg[3 * u + j];
        err.add(name() + ": tri_seg differs across the edge (" +
                (s == GDMR_NONE ? std::string("none") : std::to_string(s)) + " here, " +
                (s2 == GDMR_NONE ? std::string("none") : std::to_string(s2)) + " in twin " + cx.edge_name(n) + ")");
        continue;
      }
      if (s != GDMR_NONE) segment_edge_on_segment(cx, e, s, err);
      if (opt.delaunay && (s == GDMR_NONE || opt.conforming) && cx.tri_ok[t] && cx.tri_ok[u]) {
        const Vec2 a = m.points[m.tri_v[3 * t]], b = m.points[m.tri_v[3 * t + 1]], c = m.points[m.tri_v[3 * t + 2]];
        const uint32_t d = m.apex(n);
        if (incircle(a, b, c, m.points[d]) > 0)
          err.add(name() + ": not locally Delaunay: vertex " + std::to_string(d) + " of triangle " +
                  std::to_string(u) + " lies strictly inside the circumcircle of " + cx.tri_name(t) +
                  (s != GDMR_NONE ? " (edge is on segment " + std::to_string(s) + ")" : ""));
      }
    }
  }
}

void vertex_range(const CheckContext& cx, uint32_t begin, uint32_t end, Errors& err) {
  const Mesh& m = cx.m;
  const uint32_t nseg = static_cast<uint32_t>(m.segments.size());
  for (uint32_t v = begin; v < end; ++v) {
    const uint32_t k = m.vert_kind[v];
    if (k == GDMR_VERT_INPUT || k == GDMR_VERT_FREE) continue;
    if (k >= nseg) {
      err.add("vertex " + std::to_string(v) + ": vert_kind " + std::to_string(k) + " is not a segment id (" +
              std::to_string(nseg) + " segments)");
      continue;
    }
    if (!cx.on_segment(m.points[v], k))
      err.add("vertex " + std::to_string(v) + " " + fmt_point(m.points[v]) + ": vert_kind says " + cx.seg_name(k) +
              " but it is not on it");
  }
}

}  // namespace

bool check_sizes(CheckContext& cx) {
  const Mesh& m = cx.m;
  bool fatal = false;
  if (m.tri_v.size() % 3 != 0) {
    cx.error("tri_v has " + std::to_string(m.tri_v.size()) + " entries, not a multiple of 3");
    fatal = true;
  } else if (m.tri_v.size() / 3 > GDMR_MAX_TRIANGLES) {
    cx.error("more triangles than an edge reference can address");
    fatal = true;
  }
  if (m.tri_n.size() != m.tri_v.size()) {
    cx.error("tri_n has " + std::to_string(m.tri_n.size()) + " entries, tri_v " + std::to_string(m.tri_v.size()));
    fatal = true;
  }
  if (m.tri_seg.size() != m.tri_v.size()) {
    cx.error("tri_seg has " + std::to_string(m.tri_seg.size()) + " entries, tri_v " + std::to_string(m.tri_v.size()));
    fatal = true;
  }
  if (m.vert_kind.size() != m.points.size()) {
    cx.error("vert_kind has " + std::to_string(m.vert_kind.size()) + " entries for " +
             std::to_string(m.points.size()) + " points");
    fatal = true;
  }
  if (fatal) return false;
  if ((!m.regions.empty() || !m.tri_region.empty()) && m.tri_region.size() != m.tri_v.size() / 3)
    cx.error("tri_region has " + std::to_string(m.tri_region.size()) + " entries for " +
             std::to_string(m.tri_v.size() / 3) + " triangles");
  if (m.num_input_vertices > m.num_vertices())
    cx.error("num_input_vertices " + std::to_string(m.num_input_vertices) + " exceeds the " +
             std::to_string(m.num_vertices()) + " points");
  const uint32_t nv = m.num_vertices();
  for (uint32_t s = 0; s < m.segments.size(); ++s) {
    const Segment& g = m.segments[s];
    if (g.a >= nv || g.b >= nv) {
      cx.error("segment " + std::to_string(s) + " has an endpoint id >= " + std::to_string(nv));
      fatal = true;
    } else if (m.points[g.a] == m.points[g.b]) {
      cx.error(cx.seg_name(s) + " is degenerate (its endpoints coincide)");
    }
  }
  return !fatal;
}

void check_triangles(CheckContext& cx, QualityChecks& quality) {
  struct Chunk {
    Errors errors;
    TriangleMeasures measures;
  };
  const uint32_t nt = cx.m.num_triangles();
  cx.tri_ok.assign(nt, 0);
  cx.chunked<Chunk>(
      nt, [&] { return Chunk{cx.chunk_errors(), {}}; },
      [&](uint32_t begin, uint32_t end, Chunk& c) { triangle_range(cx, quality, begin, end, c.measures, c.errors); },
      [&](Chunk& c) {
        cx.merge(c.errors);
        quality.merge(c.measures);
      });
  quality.finish();
}

void check_edges(CheckContext& cx) {
  cx.chunked_errors(cx.m.num_triangles(),
                    [&](uint32_t begin, uint32_t end, Errors& err) { edge_range(cx, begin, end, err); });
}

void check_vertices(CheckContext& cx) {
  cx.chunked_errors(cx.m.num_vertices(),
                    [&](uint32_t begin, uint32_t end, Errors& err) { vertex_range(cx, begin, end, err); });
}

}  // namespace gdmr::checks
