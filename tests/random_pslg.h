// A seeded generator of random valid PSLGs for the property suites: a star-shaped outer polygon, a few small star
// holes, internal chords (some dangling, some floating free) and, on request, a V of two segments meeting at a small
// angle. Every piece is accepted only after exact-predicate tests against everything placed before it (no crossing,
// no touching except at a shared endpoint, no collinear overlap, inside the domain), so the result is valid by
// construction; the suites still run it through validate_pslg as an independent check.
//
// Header-only (tests/CMakeLists.txt compiles only test_*.cpp). The random stream is std::mt19937_64, whose output the
// standard fixes, turned into numbers by hand (the <random> distributions differ between standard libraries), so a
// seed names the same PSLG everywhere.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/predicates.h"
#include "core/pslg.h"

namespace gdmr {

struct RandomPslgOptions {
  int min_outer = 5, max_outer = 60;  // outer polygon vertex count
  int max_holes = 5;                  // 0..max_holes holes
  int max_chords = 10;                // 0..max_chords internal segments
  bool small_angle_v = false;         // add two segments sharing a free apex at an angle in [v_min_deg, v_max_deg]
  double v_min_deg = 5, v_max_deg = 20;
  // Smallest angle allowed between two segments at a shared vertex (pieces making a smaller one are retried; the
  // outer polygon is redrawn). 0 accepts anything. The V, when asked for, is exempt from this floor.
  double min_input_angle_deg = 0;
};

struct RandomPslg {
  Pslg pslg;
  uint64_t seed = 0;
  int outer_vertices = 0, holes = 0, chords = 0, free_points = 0;
  double v_angle_deg = 0;          // the V's angle, 0 without one
  double min_input_angle_deg = 360;  // smallest angle between two segments at a shared vertex
  double area_estimate = 0;        // outer polygon minus holes (shoelace, floating point)
  std::string describe() const {
    return "seed " + std::to_string(seed) + ": " + std::to_string(pslg.points.size()) + " vertices, " +
           std::to_string(pslg.segments.size()) + " segments (outer " + std::to_string(outer_vertices) + ", holes " +
           std::to_string(holes) + ", chords " + std::to_string(chords) + ", free points " +
           std::to_string(free_points) + "), min input angle " + std::to_string(min_input_angle_deg) + " deg" +
           (v_angle_deg > 0 ? ", V " + std::to_string(v_angle_deg) + " deg" : "");
  }
};

namespace rpslg {

inline constexpr double kPi = 3.14159265358979323846;

// Uniform numbers from the standard-fixed engine output.
class Rng {
 public:
  explicit Rng(uint64_t seed) : g_(seed) {}
  double unit() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  int range(int lo, int hi) { return lo + static_cast<int>(g_() % static_cast<uint64_t>(hi - lo + 1)); }  // [lo, hi]

 private:
  std::mt19937_64 g_;
};

// Is c on the closed segment [a, b], given that a, b, c are collinear? Coordinate comparisons are exact.
inline bool on_collinear_segment(Vec2 a, Vec2 b, Vec2 c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
         c.y <= std::max(a.y, b.y);
}

// Do the closed segments (a, b) and (c, d) share any point?
inline bool closed_segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d), o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on_collinear_segment(a, b, c)) || (o2 == 0 && on_collinear_segment(a, b, d)) ||
         (o3 == 0 && on_collinear_segment(c, d, a)) || (o4 == 0 && on_collinear_segment(c, d, b));
}

// May segments (a, b) and (c, d) (vertex ids into pts, all coordinates distinct) coexist in a PSLG? Only a shared
// endpoint is allowed, and then the two must not run along each other from it.
inline bool segments_conflict(const std::vector<Vec2>& pts, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  const int shared = (a == c) + (a == d) + (b == c) + (b == d);
  if (shared >= 2) return true;  // the same segment twice
  if (shared == 1) {
    const uint32_t s = (a == c || a == d) ? a : b;
    const uint32_t u = s == a ? b : a, w = (c == s) ? d : c;
    const Vec2 ps = pts[s], pu = pts[u], pw = pts[w];
    // Collinear and leaving s the same way: one lies along the other.
    return orient2d(ps, pu, pw) == 0 && dot(pu - ps, pw - ps) > 0;
  }
  return closed_segments_meet(pts[a], pts[b], pts[c], pts[d]);
}

// Is p strictly inside the closed polygon loop (vertex ids in order)? False on its boundary. Exact: a crossing
// count whose side tests are orient2d and whose half-open y comparisons are exact.
inline bool strictly_inside(const std::vector<Vec2>& pts, const std::vector<uint32_t>& loop, Vec2 p) {
  int winding = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const Vec2 a = pts[loop[i]], b = pts[loop[(i + 1) % loop.size()]];
    const int o = orient2d(a, b, p);
    if (o == 0 && on_collinear_segment(a, b, p)) return false;
    if (a.y <= p.y && p.y < b.y && o > 0) ++winding;
    if (b.y <= p.y && p.y < a.y && o < 0) --winding;
  }
  return winding != 0;
}

// Angle in degrees at v between the directions to p and q.
inline double angle_at(Vec2 v, Vec2 p, Vec2 q) {
  const Vec2 a = p - v, b = q - v;
  return std::atan2(std::fabs(cross(a, b)), dot(a, b)) * 57.29577951308232;
}

// Smallest angle between two segments sharing an endpoint (360 when no two segments share one).
inline double min_input_angle(const Pslg& p) {
  std::vector<std::vector<uint32_t>> other(p.points.size());
  for (const Segment& s : p.segments) {
    other[s.a].push_back(s.b);
    other[s.b].push_back(s.a);
  }
  double best = 360;
  for (uint32_t v = 0; v < other.size(); ++v)
    for (size_t i = 0; i < other[v].size(); ++i)
      for (size_t j = i + 1; j < other[v].size(); ++j)
        best = std::min(best, angle_at(p.points[v], p.points[other[v][i]], p.points[other[v][j]]));
  return best;
}

// Signed shoelace area of a loop.
inline double loop_area(const std::vector<Vec2>& pts, const std::vector<uint32_t>& loop) {
  double a = 0;
  for (size_t i = 0; i < loop.size(); ++i) a += cross(pts[loop[i]], pts[loop[(i + 1) % loop.size()]]);
  return 0.5 * a;
}

// Builds the PSLG piece by piece; each add_* checks the piece against everything already there and leaves the
// builder unchanged when it does not fit.
class Builder {
 public:
  Builder(Vec2 center, double scale, double min_angle) : c_(center), s_(scale), min_angle_(min_angle) {}
  Vec2 to_world(Vec2 u) const { return c_ + u * s_; }
  const std::vector<Vec2>& points() const { return pts_; }

  // A closed loop through new vertices at world positions w. The first loop is the outer boundary; later ones are
  // holes, each with its hole point `inner` (which must be strictly inside it).
  bool add_loop(const std::vector<Vec2>& w, Vec2 inner, bool is_hole) {
    const uint32_t base = static_cast<uint32_t>(pts_.size());
    for (Vec2 p : w)
      if (has_point(p)) return false;
    std::vector<Vec2> trial = pts_;
    trial.insert(trial.end(), w.begin(), w.end());
    std::vector<uint32_t> loop;
    for (uint32_t i = 0; i < w.size(); ++i) loop.push_back(base + i);
    const auto n = static_cast<uint32_t>(w.size());
    // The loop itself must be simple ...
    for (uint32_t i = 0; i < n; ++i)
      for (uint32_t j = i + 1; j < n; ++j)
        if (segments_conflict(trial, base + i, base + (i + 1) % n, base + j, base + (j + 1) % n)) return false;
    // ... and touch nothing placed before.
    for (uint32_t i = 0; i < n; ++i)
      for (const Segment& g : segs_)
        if (segments_conflict(trial, base + i, base + (i + 1) % n, g.a, g.b)) return false;
    if (is_hole) {
      if (!strictly_inside(trial, loop, inner)) return false;
      if (!strictly_inside(trial, outer_, trial[base])) return false;  // inside the outer boundary
      for (const auto& h : hole_loops_)
        if (strictly_inside(trial, h, trial[base]) || strictly_inside(trial, loop, trial[h[0]])) return false;
      // No earlier chord or free point may end up inside the new hole (loops cross nothing, so testing one
      // point of each segment settles it).
      for (const Segment& g : segs_)
        if (strictly_inside(trial, loop, trial[g.a])) return false;
    }
    if (!angles_ok_after(trial, loop, true)) return false;
    pts_ = std::move(trial);
    for (uint32_t i = 0; i < n; ++i) segs_.push_back({base + i, base + (i + 1) % n, is_hole ? 2 + num_holes_ : 1});
    if (is_hole) {
      hole_loops_.push_back(loop);
      holes_.push_back({inner});
      ++num_holes_;
    } else {
      outer_ = loop;
    }
    return true;
  }

  // A segment between vertex ids or new points: a or b may be kNew, taking pa / pb as the new vertex's position.
  static constexpr uint32_t kNew = 0xFFFFFFFFu;
  bool add_segment(uint32_t a, uint32_t b, Vec2 pa, Vec2 pb, bool ignore_angle_floor = false) {
    std::vector<Vec2> trial = pts_;
    uint32_t added = 0;
    if (a == kNew) {
      if (has_point(pa) || !in_domain(trial, pa)) return false;
      a = static_cast<uint32_t>(trial.size());
      trial.push_back(pa);
      ++added;
    }
    if (b == kNew) {
      if (has_point(pb) || pb == pa || !in_domain(trial, pb)) return false;
      b = static_cast<uint32_t>(trial.size());
      trial.push_back(pb);
      ++added;
    }
    if (a == b) return false;
    for (const Segment& g : segs_)
      if (segments_conflict(trial, a, b, g.a, g.b)) return false;
    // A chord crossing nothing lies wholly inside or wholly outside the domain; its midpoint tells which.
    if (!in_domain(trial, (trial[a] + trial[b]) * 0.5)) return false;
    if (!ignore_angle_floor && !angles_ok_after(trial, {a, b}, false)) return false;
    pts_ = std::move(trial);
    segs_.push_back({a, b, 0});
    free_points_ += added;
    return true;
  }

  Pslg finish() const {
    Pslg p;
    p.points = pts_;
    p.point_markers.assign(pts_.size(), 0);
    for (const Segment& g : segs_)
      if (g.marker != 0) p.point_markers[g.a] = p.point_markers[g.b] = g.marker;
    p.segments = segs_;
    p.holes = holes_;
    p.has_segments_section = true;
    return p;
  }
  int num_free_points() const { return free_points_; }
  double area() const {
    double a = std::fabs(loop_area(pts_, outer_));
    for (const auto& h : hole_loops_) a -= std::fabs(loop_area(pts_, h));
    return a;
  }

 private:
  bool has_point(Vec2 p) const { return std::find(pts_.begin(), pts_.end(), p) != pts_.end(); }

  // Strictly inside the outer loop and outside every hole loop (and not on any of them).
  bool in_domain(const std::vector<Vec2>& pts, Vec2 p) const {
    if (!strictly_inside(pts, outer_, p)) return false;
    for (const auto& h : hole_loops_) {
      if (strictly_inside(pts, h, p)) return false;
      for (size_t i = 0; i < h.size(); ++i) {
        const Vec2 a = pts[h[i]], b = pts[h[(i + 1) % h.size()]];
        if (orient2d(a, b, p) == 0 && on_collinear_segment(a, b, p)) return false;
      }
    }
    return true;
  }

  // Would the new edges (a closed loop, or one segment as a 2-vertex path) keep every angle between segments at a
  // shared vertex at or above the floor?
  bool angles_ok_after(const std::vector<Vec2>& pts, const std::vector<uint32_t>& chain, bool closed) const {
    if (min_angle_ <= 0) return true;
    std::vector<Segment> all = segs_;
    const size_t n = chain.size(), m = closed ? n : n - 1;
    for (size_t i = 0; i < m; ++i) all.push_back({chain[i], chain[(i + 1) % n], 0});
    for (uint32_t v : chain) {
      std::vector<uint32_t> nb;
      for (const Segment& g : all) {
        if (g.a == v) nb.push_back(g.b);
        if (g.b == v) nb.push_back(g.a);
      }
      for (size_t i = 0; i < nb.size(); ++i)
        for (size_t j = i + 1; j < nb.size(); ++j)
          if (angle_at(pts[v], pts[nb[i]], pts[nb[j]]) < min_angle_) return false;
    }
    return true;
  }

  Vec2 c_;
  double s_;
  double min_angle_;
  std::vector<Vec2> pts_;
  std::vector<Segment> segs_;
  std::vector<Hole> holes_;
  std::vector<uint32_t> outer_;
  std::vector<std::vector<uint32_t>> hole_loops_;
  int num_holes_ = 0, free_points_ = 0;
};

// Vertices of a star polygon around `center` (unit coordinates): n stratified angles, so every angular gap is under
// 180 degrees for n >= 4 and the polygon is star-shaped about its centre; radii in [r * (1 - rough), r].
inline std::vector<Vec2> star(Rng& rng, Vec2 center, int n, double r, double rough, bool clockwise) {
  std::vector<Vec2> out;
  const double phase = rng.uniform(0, 2 * kPi);
  for (int i = 0; i < n; ++i) {
    const double t = phase + 2 * kPi * (i + 0.1 + 0.8 * rng.unit()) / n;
    const double rr = r * (1 - rough * rng.unit());
    out.push_back({center.x + rr * std::cos(t), center.y + rr * std::sin(t)});
  }
  if (clockwise) std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace rpslg

inline RandomPslg random_pslg(uint64_t seed, const RandomPslgOptions& opt = {}) {
  rpslg::Rng rng(seed * 0x9E3779B97F4A7C15ull + 12345);
  // World placement: a power-of-two scale from 1/16 to 256 and an offset of a few sizes, so that coordinates are not
  // all near the origin and the refiner's tolerances meet different magnitudes.
  const double scale = std::ldexp(1.0, rng.range(-4, 8));
  const Vec2 center{scale * rng.uniform(-4, 4), scale * rng.uniform(-4, 4)};
  for (;;) {  // a draw that cannot be completed (outer loop below the angle floor, V not fitting) starts over
    rpslg::Builder b(center, scale, opt.min_input_angle_deg);
    RandomPslg out;
    out.seed = seed;
    auto world = [&](const std::vector<Vec2>& unit) {
      std::vector<Vec2> w;
      for (Vec2 u : unit) w.push_back(b.to_world(u));
      return w;
    };
    const int n = rng.range(opt.min_outer, opt.max_outer);
    const double rough = rng.uniform(0, 0.65);
    if (!b.add_loop(world(rpslg::star(rng, {0, 0}, n, 1.0, rough, false)), {}, false)) continue;
    out.outer_vertices = n;
    if (opt.small_angle_v) {
      // Placed first so that it always fits: a short V near the centre of the outer polygon.
      const double alpha = rng.uniform(opt.v_min_deg, opt.v_max_deg);
      bool placed = false;
      for (int t = 0; t < 200 && !placed; ++t) {
        const Vec2 apex{rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15)};
        const double phi = rng.uniform(0, 2 * rpslg::kPi), l1 = rng.uniform(0.08, 0.3), l2 = rng.uniform(0.08, 0.3);
        const double phi2 = phi + alpha * rpslg::kPi / 180;
        const Vec2 p1{apex.x + l1 * std::cos(phi), apex.y + l1 * std::sin(phi)};
        const Vec2 p2{apex.x + l2 * std::cos(phi2), apex.y + l2 * std::sin(phi2)};
        if (!b.add_segment(rpslg::Builder::kNew, rpslg::Builder::kNew, b.to_world(apex), b.to_world(p1), true))
          continue;
        const auto apex_id = static_cast<uint32_t>(b.points().size() - 2);
        if (!b.add_segment(apex_id, rpslg::Builder::kNew, {}, b.to_world(p2), true)) {
          // Cannot retract the first leg: start the whole PSLG over.
          break;
        }
        out.v_angle_deg = rpslg::angle_at(b.points()[apex_id], b.points()[apex_id + 1], b.points()[apex_id + 2]);
        out.chords += 2;
        placed = true;
      }
      if (!placed) continue;
    }
    const int holes = rng.range(0, opt.max_holes);
    for (int h = 0; h < holes; ++h) {
      for (int t = 0; t < 50; ++t) {
        const Vec2 hc{rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8)};
        const double hr = rng.uniform(0.03, 0.15);
        const auto ring = rpslg::star(rng, hc, rng.range(3, 8), hr, rng.uniform(0, 0.5), rng.unit() < 0.5);
        // A triangle hole is star-shaped about its centroid, not necessarily about hc: use a point sure to be inside.
        Vec2 inner = hc;
        if (ring.size() == 3) inner = (ring[0] + ring[1] + ring[2]) * (1.0 / 3.0);
        if (b.add_loop(world(ring), b.to_world(inner), true)) {
          ++out.holes;
          break;
        }
      }
    }
    const int chords = rng.range(0, opt.max_chords);
    for (int k = 0; k < chords; ++k) {
      for (int t = 0; t < 50; ++t) {
        const auto nv = static_cast<int>(b.points().size());
        const int type = rng.range(0, 2);
        const double phi = rng.uniform(0, 2 * rpslg::kPi), len = rng.uniform(0.05, 0.6);
        bool ok = false;
        if (type == 0) {  // vertex to vertex
          const auto a = static_cast<uint32_t>(rng.range(0, nv - 1)), c = static_cast<uint32_t>(rng.range(0, nv - 1));
          ok = b.add_segment(a, c, {}, {});
        } else if (type == 1) {  // dangling from a vertex into the domain
          const auto a = static_cast<uint32_t>(rng.range(0, nv - 1));
          const Vec2 pa = b.points()[a];
          ok = b.add_segment(a, rpslg::Builder::kNew, {}, {pa.x + scale * len * std::cos(phi), pa.y + scale * len * std::sin(phi)});
        } else {  // floating free
          const Vec2 p = b.to_world({rng.uniform(-0.9, 0.9), rng.uniform(-0.9, 0.9)});
          ok = b.add_segment(rpslg::Builder::kNew, rpslg::Builder::kNew, p,
                             {p.x + scale * len * std::cos(phi), p.y + scale * len * std::sin(phi)});
        }
        if (ok) {
          ++out.chords;
          break;
        }
      }
    }
    out.pslg = b.finish();
    out.free_points = b.num_free_points();
    out.area_estimate = b.area();
    out.min_input_angle_deg = rpslg::min_input_angle(out.pslg);
    return out;
  }
}

}  // namespace gdmr
