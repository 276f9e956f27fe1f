#include "check/checker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "check/parallel_chunks.h"
#include "check/scaled_check.h"
#include "core/geometry.h"
#include "core/predicates.h"
#include "refine/sizing_field.h"

namespace gdmr {
namespace {

std::string fmt_point(Vec2 p) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g)", p.x, p.y);
  return buf;
}

std::string fmt_num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// One chunk's (or one serial pass's) errors: the first max_messages described, all counted.
struct Errors {
  size_t cap = 0;
  std::vector<std::string> messages;
  uint64_t count = 0;
  void add(const std::string& msg) {
    ++count;
    if (messages.size() < cap) messages.push_back(msg);
  }
};

// What one chunk of triangles() measures. The total area of a million triangles is compared at a relative 1e-9,
// hence the compensated sum (chunk sums are combined compensated too).
struct TriangleChunk {
  Errors errors;
  uint64_t exempt = 0, counted = 0;
  double min_ang = std::numeric_limits<double>::infinity(), max_ang = 0, max_re2 = 0;
  double min_area = std::numeric_limits<double>::infinity(), max_area = 0, quality_sum = 0;
  CompensatedSum area;
};

class Checker {
 public:
  Checker(const Mesh& m, const CheckOptions& opt, CheckReport& r)
      : m_(m),
        opt_(opt),
        r_(r),
        threads_(check_threads(opt.threads, m.tri_v.size() / 3, opt.parallel_min_triangles)) {}

  void run() {
    if (!sizes()) return;
    build_segment_incidence();
    triangles();
    edges();
    vertices();
    if (opt_.pslg) {
      pslg_segments_in_table();
      segments_covered();
      holes();
    }
  }

 private:
  void error(const std::string& msg) {
    ++r_.num_errors;
    if (r_.errors.size() < opt_.max_messages) r_.errors.push_back(msg);
  }
  // A chunk's errors into the report, after those of the chunks before it: the same as reporting them serially.
  void merge(Errors& e) {
    r_.num_errors += e.count;
    for (std::string& msg : e.messages) {
      if (r_.errors.size() >= opt_.max_messages) break;
      r_.errors.push_back(std::move(msg));
    }
  }
  Errors chunk_errors() const { return Errors{opt_.max_messages, {}, 0}; }

  // Runs body(begin, end, state) over the chunks of [0, n) on threads_ threads, one State per chunk (made by
  // init() on the worker, filled on its stack so that neighbouring chunks share no cache line, then stored in the
  // chunk's own slot), then hands the states to merge_one in chunk order.
  template <class State, class Init, class Body, class Merge>
  void chunked(size_t n, Init init, Body body, Merge merge_one) {
    std::vector<State> states(num_chunks(n));
    for_each_chunk(n, threads_, [&](size_t k, size_t begin, size_t end) {
      State st = init();
      body(static_cast<uint32_t>(begin), static_cast<uint32_t>(end), st);
      states[k] = std::move(st);
    });
    for (State& st : states) merge_one(st);
  }
  // The common case: a pass whose chunks only report errors.
  template <class Body>
  void chunked_errors(size_t n, Body body) {
    chunked<Errors>(n, [&] { return chunk_errors(); }, body, [&](Errors& e) { merge(e); });
  }

  std::string tri_name(uint32_t t) const {
    return "triangle " + std::to_string(t) + " (" + std::to_string(m_.tri_v[3 * t]) + ", " +
           std::to_string(m_.tri_v[3 * t + 1]) + ", " + std::to_string(m_.tri_v[3 * t + 2]) + ")";
  }
  std::string edge_name(uint32_t ref) const {
    return "edge " + std::to_string(GDMR_EDGE_IDX(ref)) + " of triangle " + std::to_string(GDMR_EDGE_TRI(ref)) +
           " (" + std::to_string(m_.org(ref)) + " -> " + std::to_string(m_.dst(ref)) + ")";
  }
  std::string seg_name(uint32_t s) const {
    const Segment& g = m_.segments[s];
    return "segment " + std::to_string(s) + " (" + std::to_string(g.a) + " -> " + std::to_string(g.b) + ")";
  }

  // Whether p lies on segment s: within 1e-9 of its length of the line through it, and between its endpoints.
  // The floor of a few ulps of the coordinates is there because a Steiner point computed in doubles cannot be
  // closer to the exact line than its own rounding, which for a short segment far from the origin exceeds 1e-9
  // of the length.
  bool on_segment(Vec2 p, uint32_t s) const {
    const Vec2 a = m_.points[m_.segments[s].a], b = m_.points[m_.segments[s].b];
    const Vec2 d = b - a;
    const double len2 = dot(d, d);
    if (len2 == 0) return p == a;
    const double len = std::sqrt(len2);
    const double mag = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y)});
    const double tol = 1e-9 * len + 8 * kEps * mag;
    const Vec2 ap = p - a;
    if (std::fabs(cross(d, ap)) / len > tol) return false;
    const double along = dot(d, ap) / len;
    return along >= -tol && along <= len + tol;
  }

  // How far the total area may honestly drift from the input's: every Steiner point on a slanted segment is rounded
  // to doubles, off the segment by up to the ulp term on_segment() allows, so the boundary may sweep that width
  // along each segment's length. Negligible near the origin; it is what lets 1e9 + 1e-3 features pass.
  double rounding_area_slack() const {
    double slack = 0;
    for (const Segment& g : m_.segments) {
      const Vec2 a = m_.points[g.a], b = m_.points[g.b];
      const double mag = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y)});
      slack += 8 * kEps * mag * std::sqrt(dist2(a, b));
    }
    return slack;
  }

  // Parameter of p along segment s (0 at a, 1 at b).
  double param(Vec2 p, uint32_t s) const {
    const Vec2 a = m_.points[m_.segments[s].a], b = m_.points[m_.segments[s].b];
    const Vec2 d = b - a;
    return dot(p - a, d) / dot(d, d);
  }

  bool sizes() {
    bool fatal = false;
    if (m_.tri_v.size() % 3 != 0) {
      error("tri_v has " + std::to_string(m_.tri_v.size()) + " entries, not a multiple of 3");
      fatal = true;
    } else if (m_.tri_v.size() / 3 > GDMR_MAX_TRIANGLES) {
      error("more triangles than an edge reference can address");
      fatal = true;
    }
    if (m_.tri_n.size() != m_.tri_v.size()) {
      error("tri_n has " + std::to_string(m_.tri_n.size()) + " entries, tri_v " + std::to_string(m_.tri_v.size()));
      fatal = true;
    }
    if (m_.tri_seg.size() != m_.tri_v.size()) {
      error("tri_seg has " + std::to_string(m_.tri_seg.size()) + " entries, tri_v " +
            std::to_string(m_.tri_v.size()));
      fatal = true;
    }
    if (m_.vert_kind.size() != m_.points.size()) {
      error("vert_kind has " + std::to_string(m_.vert_kind.size()) + " entries for " +
            std::to_string(m_.points.size()) + " points");
      fatal = true;
    }
    if (fatal) return false;
    if ((!m_.regions.empty() || !m_.tri_region.empty()) && m_.tri_region.size() != m_.tri_v.size() / 3)
      error("tri_region has " + std::to_string(m_.tri_region.size()) + " entries for " +
            std::to_string(m_.tri_v.size() / 3) + " triangles");
    if (m_.num_input_vertices > m_.num_vertices())
      error("num_input_vertices " + std::to_string(m_.num_input_vertices) + " exceeds the " +
            std::to_string(m_.num_vertices()) + " points");
    const uint32_t nv = m_.num_vertices();
    for (uint32_t s = 0; s < m_.segments.size(); ++s) {
      const Segment& g = m_.segments[s];
      if (g.a >= nv || g.b >= nv) {
        error("segment " + std::to_string(s) + " has an endpoint id >= " + std::to_string(nv));
        fatal = true;
      } else if (m_.points[g.a] == m_.points[g.b]) {
        error(seg_name(s) + " is degenerate (its endpoints coincide)");
      }
    }
    return !fatal;
  }

  // Segments incident to each vertex as an endpoint (CSR), for the small-angle exemption. Only vertices up to the
  // highest endpoint id get an entry (the input vertices, normally): this is serial, and a 100M-triangle mesh has
  // 50M vertices but a few thousand endpoints.
  void build_segment_incidence() {
    uint32_t nv = 0;
    for (const Segment& g : m_.segments) nv = std::max({nv, g.a + 1, g.b + 1});  // ids < num_vertices (sizes())
    inc_start_.assign(static_cast<size_t>(nv) + 1, 0);
    for (const Segment& g : m_.segments) {
      ++inc_start_[g.a + 1];
      ++inc_start_[g.b + 1];
    }
    for (uint32_t v = 0; v < nv; ++v) inc_start_[v + 1] += inc_start_[v];
    inc_.resize(inc_start_[nv]);
    std::vector<uint32_t> fill(inc_start_.begin(), inc_start_.end() - 1);
    for (uint32_t s = 0; s < m_.segments.size(); ++s) {
      inc_[fill[m_.segments[s].a]++] = s;
      inc_[fill[m_.segments[s].b]++] = s;
    }
  }

  // The segments vertex v lies on: its own (vert_kind) for a Steiner point, those it ends for an input vertex.
  void segments_of(uint32_t v, std::vector<uint32_t>& out) const {
    out.clear();
    if (m_.vert_kind[v] < m_.segments.size()) out.push_back(m_.vert_kind[v]);
    if (v + 1 < inc_start_.size())
      for (uint32_t k = inc_start_[v]; k < inc_start_[v + 1]; ++k) out.push_back(inc_[k]);
  }

  // The angle at p between segments s and r, which share p as an endpoint, in degrees.
  double angle_between(uint32_t s, uint32_t r, uint32_t p) const {
    const Segment& gs = m_.segments[s];
    const Segment& gr = m_.segments[r];
    const Vec2 o = m_.points[p];
    const Vec2 u = m_.points[gs.a == p ? gs.b : gs.a] - o;
    const Vec2 w = m_.points[gr.a == p ? gr.b : gr.a] - o;
    return std::atan2(std::fabs(cross(u, w)), dot(u, w)) * 57.29577951308232;
  }

  // Small-input-angle exemption: some shortest edge of t joins a point on segment s to a point on segment r != s
  // where s and r share an endpoint at which they meet below small_angle_deg. No Ruppert variant can fix such a
  // triangle, so the refiner leaves it and the checker counts it separately. su, sv: the caller's scratch.
  bool exempt(uint32_t t, const TriangleShape& sh, std::vector<uint32_t>& su, std::vector<uint32_t>& sv) const {
    const double shortest = sh.shortest2();
    for (uint32_t i = 0; i < 3; ++i) {
      if (sh.l2[i] != shortest) continue;
      segments_of(m_.tri_v[3 * t + i], su);
      segments_of(m_.tri_v[3 * t + (i + 1) % 3], sv);
      for (uint32_t s : su)
        for (uint32_t r : sv) {
          if (s == r) continue;
          const Segment& gs = m_.segments[s];
          const Segment& gr = m_.segments[r];
          for (uint32_t p : {gs.a, gs.b})
            if ((p == gr.a || p == gr.b) && angle_between(s, r, p) < opt_.small_angle_deg) return true;
        }
    }
    return false;
  }

  void triangles() {
    const uint32_t nt = m_.num_triangles();
    tri_ok_.assign(nt, 0);
    // Merged as a serial loop would have found them: ties keep the first value either way.
    const TriangleChunk init;
    uint64_t counted = 0;
    double min_ang = init.min_ang, max_ang = init.max_ang, max_re2 = init.max_re2, min_area = init.min_area,
           max_area = init.max_area;
    CompensatedSum quality_sum, area;
    chunked<TriangleChunk>(
        nt,
        [&] {
          TriangleChunk c;
          c.errors = chunk_errors();
          return c;
        },
        [&](uint32_t begin, uint32_t end, TriangleChunk& c) { triangle_range(begin, end, c); },
        [&](TriangleChunk& c) {
          merge(c.errors);
          r_.exempt_triangles += c.exempt;
          min_ang = std::min(min_ang, c.min_ang);
          max_ang = std::max(max_ang, c.max_ang);
          max_re2 = std::max(max_re2, c.max_re2);
          min_area = std::min(min_area, c.min_area);
          max_area = std::max(max_area, c.max_area);
          quality_sum.add(c.quality_sum);
          area.add(c.area);
          counted += c.counted;
        });
    if (counted > 0) {
      r_.min_angle_deg = min_ang;
      r_.max_angle_deg = max_ang;
      r_.max_radius_edge = std::sqrt(max_re2);
      r_.mean_quality = quality_sum.value() / static_cast<double>(counted);
      r_.area = area.value();
      r_.min_area = min_area;
      r_.max_area_found = max_area;
    }
    if (opt_.expected_area > 0 &&
        !(std::fabs(r_.area - opt_.expected_area) <= opt_.rel_area_tol * opt_.expected_area + rounding_area_slack()))
      error("total area " + fmt_num(r_.area) + " differs from the expected " + fmt_num(opt_.expected_area) +
            " (relative " + fmt_num(std::fabs(r_.area - opt_.expected_area) / opt_.expected_area) + ")");
  }

  // Triangles [begin, end): validity into tri_ok_ (these indices only), measures and errors into c.
  void triangle_range(uint32_t begin, uint32_t end, TriangleChunk& c) {
    const uint32_t nv = m_.num_vertices();
    const double inf = std::numeric_limits<double>::infinity();
    const bool check_angle = opt_.min_angle_deg > 0;
    const bool check_area = opt_.max_area > 0 || opt_.regional_areas || opt_.sizing;
    std::vector<uint32_t> su, sv;  // exempt()'s scratch
    for (uint32_t t = begin; t < end; ++t) {
      const uint32_t a = m_.tri_v[3 * t], b = m_.tri_v[3 * t + 1], c3 = m_.tri_v[3 * t + 2];
      if (a >= nv || b >= nv || c3 >= nv) {
        c.errors.add(tri_name(t) + ": vertex id out of range (" + std::to_string(nv) + " vertices)");
        continue;
      }
      const Vec2 pa = m_.points[a], pb = m_.points[b], pc = m_.points[c3];
      const int o = orient2d(pa, pb, pc);
      if (o < 0) {
        c.errors.add(tri_name(t) + ": clockwise (orient2d < 0)");
        continue;
      }
      if (o == 0) {
        c.errors.add(tri_name(t) + ": degenerate (its vertices are collinear" +
                     std::string(a == b || b == c3 || c3 == a ? " or repeated" : "") + ")");
        continue;
      }
      tri_ok_[t] = 1;
      const TriangleShape sh = shape(pa, pb, pc);
      ++c.counted;
      const double lo = sh.min_angle_deg();
      c.min_ang = std::min(c.min_ang, lo);
      c.max_ang = std::max(c.max_ang, sh.max_angle_deg());
      c.max_re2 = std::max(c.max_re2, sh.radius_edge2());
      c.quality_sum += sh.quality();
      c.area.add(sh.area);
      c.min_area = std::min(c.min_area, sh.area);
      c.max_area = std::max(c.max_area, sh.area);

      if (check_angle && lo < opt_.min_angle_deg - opt_.angle_tol_deg) {
        if (exempt(t, sh, su, sv))
          ++c.exempt;
        else
          c.errors.add(tri_name(t) + ": smallest angle " + fmt_num(lo) + " deg is below the bound " +
                       fmt_num(opt_.min_angle_deg));
      }
      if (check_area) {
        double bound = opt_.max_area > 0 ? opt_.max_area : inf;
        if (opt_.regional_areas && t < m_.tri_region.size()) {
          const uint32_t reg = m_.tri_region[t];
          if (reg < m_.regions.size() && m_.regions[reg].max_area > 0)
            bound = std::min(bound, m_.regions[reg].max_area);
        }
        if (opt_.sizing) bound = std::min(bound, opt_.sizing->area_bound(pa, pb, pc));
        if (sh.area > bound * (1 + opt_.area_tol))
          c.errors.add(tri_name(t) + ": area " + fmt_num(sh.area) + " exceeds the bound " + fmt_num(bound));
      }
    }
  }

  bool ids_ok(uint32_t t) const {
    const uint32_t nv = m_.num_vertices();
    return m_.tri_v[3 * t] < nv && m_.tri_v[3 * t + 1] < nv && m_.tri_v[3 * t + 2] < nv;
  }

  void edges() {
    chunked_errors(m_.num_triangles(), [&](uint32_t begin, uint32_t end, Errors& err) { edge_range(begin, end, err); });
  }

  // The edges of triangles [begin, end). Reads tri_ok_ of any triangle (triangles() has finished).
  void edge_range(uint32_t begin, uint32_t end, Errors& err) const {
    const uint32_t nt = m_.num_triangles();
    const uint32_t nseg = static_cast<uint32_t>(m_.segments.size());
    for (uint32_t t = begin; t < end; ++t) {
      const bool t_ids = ids_ok(t);
      for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t e = GDMR_EDGE_REF(t, i);
        const uint32_t n = m_.tri_n[3 * t + i];
        const uint32_t s = m_.tri_seg[3 * t + i];
        // Built only when something is wrong: formatting a name for each of millions of edges would dominate.
        auto name = [&] { return edge_name(e); };
        if (s != GDMR_NONE && s >= nseg) {
          err.add(name() + ": tri_seg " + std::to_string(s) + " is not a segment id (" + std::to_string(nseg) +
                  " segments)");
          continue;
        }
        if (n == GDMR_NONE) {
          if (opt_.boundary_must_be_segment && s == GDMR_NONE)
            err.add(name() + ": boundary edge (no neighbour) that lies on no segment");
          if (s != GDMR_NONE && t_ids) segment_edge_on_segment(e, s, err);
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
        const uint32_t back = m_.tri_n[3 * u + j];
        if (back != e) {
          err.add(name() + ": neighbour link not symmetric: it names edge " + std::to_string(j) + " of triangle " +
                  std::to_string(u) + ", whose neighbour is " +
                  (back == GDMR_NONE ? std::string("none")
                                     : "edge " + std::to_string(GDMR_EDGE_IDX(back)) + " of triangle " +
                                           std::to_string(GDMR_EDGE_TRI(back))));
          continue;
        }
        if (n < e) continue;  // a symmetric pair is checked once, from its smaller reference
        if (!t_ids || !ids_ok(u)) continue;
        if (m_.org(n) != m_.dst(e) || m_.dst(n) != m_.org(e)) {
          err.add(name() + ": its twin " + edge_name(n) + " does not join the same two vertices in reverse");
          continue;
        }
        if (m_.tri_seg[3 * u + j] != s) {
          const uint32_t s2 = m_.tri_seg[3 * u + j];
          err.add(name() + ": tri_seg differs across the edge (" +
                  (s == GDMR_NONE ? std::string("none") : std::to_string(s)) + " here, " +
                  (s2 == GDMR_NONE ? std::string("none") : std::to_string(s2)) + " in twin " + edge_name(n) + ")");
          continue;
        }
        if (s != GDMR_NONE) segment_edge_on_segment(e, s, err);
        if (opt_.delaunay && (s == GDMR_NONE || opt_.conforming) && tri_ok_[t] && tri_ok_[u]) {
          const Vec2 a = m_.points[m_.tri_v[3 * t]], b = m_.points[m_.tri_v[3 * t + 1]],
                     c = m_.points[m_.tri_v[3 * t + 2]];
          const uint32_t d = m_.apex(n);
          if (incircle(a, b, c, m_.points[d]) > 0)
            err.add(name() + ": not locally Delaunay: vertex " + std::to_string(d) + " of triangle " +
                    std::to_string(u) + " lies strictly inside the circumcircle of " + tri_name(t) +
                    (s != GDMR_NONE ? " (edge is on segment " + std::to_string(s) + ")" : ""));
        }
      }
    }
  }

  void segment_edge_on_segment(uint32_t e, uint32_t s, Errors& err) const {
    for (uint32_t v : {m_.org(e), m_.dst(e)})
      if (!on_segment(m_.points[v], s))
        err.add(edge_name(e) + ": marked as " + seg_name(s) + " but vertex " + std::to_string(v) + " " +
                fmt_point(m_.points[v]) + " is not on it");
  }

  void vertices() {
    chunked_errors(m_.num_vertices(),
                   [&](uint32_t begin, uint32_t end, Errors& err) { vertex_range(begin, end, err); });
  }

  void vertex_range(uint32_t begin, uint32_t end, Errors& err) const {
    const uint32_t nseg = static_cast<uint32_t>(m_.segments.size());
    for (uint32_t v = begin; v < end; ++v) {
      const uint32_t k = m_.vert_kind[v];
      if (k == GDMR_VERT_INPUT || k == GDMR_VERT_FREE) continue;
      if (k >= nseg) {
        err.add("vertex " + std::to_string(v) + ": vert_kind " + std::to_string(k) + " is not a segment id (" +
                std::to_string(nseg) + " segments)");
        continue;
      }
      if (!on_segment(m_.points[v], k))
        err.add("vertex " + std::to_string(v) + " " + fmt_point(m_.points[v]) + ": vert_kind says " +
                seg_name(k) + " but it is not on it");
    }
  }

  // Every pslg segment must be in the mesh's table (by its endpoint pair, either direction), with the pslg's
  // vertex at the same id and place.
  void pslg_segments_in_table() {
    const Pslg& p = *opt_.pslg;
    std::unordered_map<uint64_t, uint32_t> table;
    table.reserve(m_.segments.size() * 2);
    auto key = [](uint32_t a, uint32_t b) {
      return (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    };
    for (uint32_t s = 0; s < m_.segments.size(); ++s) table.emplace(key(m_.segments[s].a, m_.segments[s].b), s);
    for (uint32_t k = 0; k < p.segments.size(); ++k) {
      const Segment& g = p.segments[k];
      if (g.a == g.b) continue;  // a zero-length input segment constrains nothing
      bool placed = true;
      for (uint32_t v : {g.a, g.b})
        if (v >= p.points.size() || v >= m_.num_vertices() || !(p.points[v] == m_.points[v])) {
          error("pslg segment " + std::to_string(k) + ": its vertex " + std::to_string(v) +
                " is not at the same id and place in the mesh");
          placed = false;
        }
      if (placed && !table.count(key(g.a, g.b)))
        error("pslg segment " + std::to_string(k) + " (" + std::to_string(g.a) + " -> " + std::to_string(g.b) +
              ") is missing from the mesh's segment table");
    }
  }

  // Each table segment s must be exactly one chain of mesh edges from a to b carrying tri_seg == s, its vertices
  // in strictly increasing order along the segment. (That they lie on the segment is checked per edge.)
  void segments_covered() {
    const uint32_t nt = m_.num_triangles();
    const uint32_t nseg = static_cast<uint32_t>(m_.segments.size());
    // Gather one directed edge per marked undirected edge (in parallel: few edges are marked, so each chunk's
    // list is short), then bucket them by segment with a counting sort, in triangle order as a serial scan would.
    auto take = [&](uint32_t t, uint32_t i) {
      const uint32_t s = m_.tri_seg[3 * t + i];
      if (s >= nseg || !ids_ok(t)) return false;
      const uint32_t n = m_.tri_n[3 * t + i];
      return n == GDMR_NONE || GDMR_EDGE_REF(t, i) < n || GDMR_EDGE_TRI(n) >= nt;
    };
    std::vector<uint32_t> marked;
    chunked<std::vector<uint32_t>>(
        nt, [] { return std::vector<uint32_t>{}; },
        [&](uint32_t begin, uint32_t end, std::vector<uint32_t>& out) {
          for (uint32_t t = begin; t < end; ++t)
            for (uint32_t i = 0; i < 3; ++i)
              if (take(t, i)) out.push_back(GDMR_EDGE_REF(t, i));
        },
        [&](std::vector<uint32_t>& part) { marked.insert(marked.end(), part.begin(), part.end()); });
    std::vector<uint32_t> start(static_cast<size_t>(nseg) + 1, 0);
    for (uint32_t e : marked) ++start[m_.seg(e) + 1];
    for (uint32_t s = 0; s < nseg; ++s) start[s + 1] += start[s];
    std::vector<uint32_t> edges(start[nseg]);
    {
      std::vector<uint32_t> fill(start.begin(), start.end() - 1);
      for (uint32_t e : marked) edges[fill[m_.seg(e)]++] = e;
    }
    struct Piece {
      double t0;
      uint32_t from, to;
    };
    std::vector<Piece> chain;
    for (uint32_t s = 0; s < nseg; ++s) {
      const Segment& g = m_.segments[s];
      if (m_.points[g.a] == m_.points[g.b]) continue;  // reported as degenerate already
      if (start[s] == start[s + 1]) {
        error(seg_name(s) + " is not covered: no mesh edge carries its id");
        continue;
      }
      chain.clear();
      bool bad = false;
      for (uint32_t k = start[s]; k < start[s + 1]; ++k) {
        uint32_t from = m_.org(edges[k]), to = m_.dst(edges[k]);
        double t0 = param(m_.points[from], s), t1 = param(m_.points[to], s);
        if (t1 < t0) {
          std::swap(from, to);
          std::swap(t0, t1);
        }
        if (!(t0 < t1)) {
          error(seg_name(s) + ": " + edge_name(edges[k]) + " does not advance along the segment");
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
          error(seg_name(s) + " is not covered by one chain of marked edges: after vertex " + std::to_string(cur) +
                " " + fmt_point(m_.points[cur]) + " the next marked edge runs " + std::to_string(p.from) + " -> " +
                std::to_string(p.to) + " (a gap, an unmarked edge, or an overlap)");
          bad = true;
          break;
        }
        cur = p.to;
      }
      if (!bad && cur != g.b)
        error(seg_name(s) + " is not covered: its chain of marked edges ends at vertex " + std::to_string(cur) +
              " " + fmt_point(m_.points[cur]) + ", not at " + std::to_string(g.b));
    }
  }

  // No triangle may contain a hole point. Holes sorted by x let each triangle test only those under its bounding
  // box. A hole point exactly on a segment edge is not "inside" (the segment bounds the hole there).
  void holes() {
    const std::vector<Hole>& hs = opt_.pslg->holes;
    if (hs.empty()) return;
    std::vector<uint32_t> order(hs.size());
    for (uint32_t k = 0; k < hs.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return hs[x].p.x < hs[y].p.x; });
    std::vector<double> xs(hs.size());
    for (size_t k = 0; k < order.size(); ++k) xs[k] = hs[order[k]].p.x;
    chunked_errors(m_.num_triangles(), [&](uint32_t begin, uint32_t end, Errors& err) {
      hole_range(begin, end, hs, order, xs, err);
    });
  }

  void hole_range(uint32_t begin, uint32_t end, const std::vector<Hole>& hs, const std::vector<uint32_t>& order,
                  const std::vector<double>& xs, Errors& err) const {
    for (uint32_t t = begin; t < end; ++t) {
      if (!tri_ok_[t]) continue;
      const Vec2 p[3] = {m_.points[m_.tri_v[3 * t]], m_.points[m_.tri_v[3 * t + 1]],
                         m_.points[m_.tri_v[3 * t + 2]]};
      const double x0 = std::min({p[0].x, p[1].x, p[2].x}), x1 = std::max({p[0].x, p[1].x, p[2].x});
      const double y0 = std::min({p[0].y, p[1].y, p[2].y}), y1 = std::max({p[0].y, p[1].y, p[2].y});
      for (size_t k = std::lower_bound(xs.begin(), xs.end(), x0) - xs.begin(); k < xs.size() && xs[k] <= x1; ++k) {
        const Vec2 h = hs[order[k]].p;
        if (h.y < y0 || h.y > y1) continue;
        bool inside = true, on_segment_edge = false;
        for (uint32_t i = 0; i < 3 && inside; ++i) {
          const int o = orient2d(p[i], p[(i + 1) % 3], h);
          if (o < 0) inside = false;
          if (o == 0 && m_.tri_seg[3 * t + i] != GDMR_NONE) on_segment_edge = true;
        }
        if (inside && !on_segment_edge)
          err.add(tri_name(t) + " lies in a hole: it contains hole point " + std::to_string(order[k]) + " " +
                  fmt_point(h));
      }
    }
  }

  const Mesh& m_;
  const CheckOptions& opt_;
  CheckReport& r_;
  std::vector<uint8_t> tri_ok_;  // ids valid and strictly counter-clockwise
  std::vector<uint32_t> inc_start_, inc_;
  const unsigned threads_;  // for the chunked passes (1: all on the calling thread)
};

}  // namespace

std::string CheckReport::summary() const {
  std::string s;
  for (const std::string& e : errors) s += e + "\n";
  if (num_errors > errors.size()) s += "... and " + std::to_string(num_errors - errors.size()) + " more\n";
  return s;
}

CheckReport check_mesh(const Mesh& m, const CheckOptions& opt) {
  if (std::optional<CheckReport> framed = check_mesh_in_frame(m, opt)) return *framed;  // coordinates far from 1
  CheckReport r;
  Checker(m, opt, r).run();
  r.ok = r.num_errors == 0;
  return r;
}

}  // namespace gdmr
