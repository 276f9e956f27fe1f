#include "io/pslg_validate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <span>

#include "core/error.h"
#include "core/geometry.h"
#include "core/predicates.h"
#include "io/segment_crossings.h"
#include "io/segment_grid.h"

namespace gdmr {
namespace {

std::string num(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}
std::string at(Vec2 p) {
  std::string s(1, '(');  // appended, not "(" + ...: GCC 12's false -Wrestrict (its bug 105329)
  s.append(num(p.x)).append(", ").append(num(p.y)).append(1, ')');
  return s;
}

// Removes the entries of an item-parallel array whose keep flag is off; arrays not sized like the items (empty
// provenance of an in-memory PSLG, say) are left alone.
template <class T>
void compact(std::vector<T>& v, const std::vector<char>& keep) {
  if (v.size() != keep.size()) return;
  size_t k = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (keep[i]) {
      if (k != i) v[k] = std::move(v[i]);  // never self-move: that empties a vector or string
      ++k;
    }
  v.resize(k);
}

// Collects the warnings of one kind, listing the first few and counting the rest: a file with a million
// duplicates should not produce a million lines.
class Warnings {
 public:
  Warnings(std::vector<std::string>& out, const char* what) : out_(out), what_(what) {}
  ~Warnings() {
    if (n_ > kShown) out_.push_back(std::to_string(n_ - kShown) + " more " + what_ + " (not listed)");
  }
  template <class Make>
  void add(Make&& make) {
    if (n_++ < kShown) out_.push_back(make());
  }

 private:
  static constexpr size_t kShown = 10;
  std::vector<std::string>& out_;
  const char* what_;
  size_t n_ = 0;
};

class Validator {
 public:
  Validator(Pslg& p, std::vector<std::string>& warnings, bool split_crossings)
      : p_(p), warnings_(warnings), split_crossings_(split_crossings) {
    base_ = p.source.empty() ? 0 : p.first_index;
    point_orig_.resize(p.points.size());
    std::iota(point_orig_.begin(), point_orig_.end(), 0u);
    seg_orig_.resize(p.segments.size());
    std::iota(seg_orig_.begin(), seg_orig_.end(), 0u);
  }

  void run() {
    check_finite();
    if (p_.points.empty()) input_error({p_.source, 0}, "the input has no vertices");
    check_segment_ends();
    merge_duplicate_vertices();
    check_not_collinear();
    drop_duplicate_segments();
    // Crossings are split in rounds: a rounded crossing point moves its pieces off the original lines by a few
    // ulps, so the next round checks them again (and splits what they now cross); the last round refuses.
    for (int round = 0; !p_.segments.empty(); ++round)
      if (!check_intersections_and_split(split_crossings_ && round < 4)) break;
    p_.segment_origin = seg_orig_;
  }

 private:
  std::string vertex(uint32_t v) const { return "vertex " + std::to_string(point_orig_[v] + base_); }
  std::string segment(uint32_t s) const { return "segment " + std::to_string(seg_orig_[s] + base_); }
  SourceLine point_line(uint32_t v) const { return v < p_.point_lines.size() ? p_.point_lines[v] : SourceLine{}; }
  SourceLine seg_line(uint32_t s) const { return s < p_.segment_lines.size() ? p_.segment_lines[s] : SourceLine{}; }
  // " (file:line)" for the second item of a message; nothing for in-memory input.
  static std::string paren(const SourceLine& s) { return s.file.empty() ? "" : " (" + where(s) + ")"; }

  void check_finite() const {
    auto finite = [](Vec2 q) { return std::isfinite(q.x) && std::isfinite(q.y); };
    for (uint32_t i = 0; i < p_.points.size(); ++i)
      if (!finite(p_.points[i])) input_error(point_line(i), vertex(i) + " has a non-finite coordinate " + at(p_.points[i]));
    for (size_t i = 0; i < p_.holes.size(); ++i)
      if (!finite(p_.holes[i].p))
        input_error(i < p_.hole_lines.size() ? p_.hole_lines[i] : SourceLine{},
                    "hole " + std::to_string(i + base_) + " has a non-finite coordinate " + at(p_.holes[i].p));
    for (size_t i = 0; i < p_.regions.size(); ++i) {
      const Region& r = p_.regions[i];
      if (!finite(r.p) || !std::isfinite(r.attribute) || std::isnan(r.max_area))
        input_error(i < p_.region_lines.size() ? p_.region_lines[i] : SourceLine{},
                    "region " + std::to_string(i + base_) + " has a non-finite value (point " + at(r.p) +
                        ", attribute " + num(r.attribute) + ", maximum area " + num(r.max_area) + ")");
    }
  }

  void check_segment_ends() const {
    const size_t n = p_.points.size();
    for (uint32_t s = 0; s < p_.segments.size(); ++s) {
      const Segment& g = p_.segments[s];
      for (uint32_t e : {g.a, g.b})
        if (e >= n)
          input_error(seg_line(s), segment(s) + " has endpoint " + std::to_string(e + base_) + ", but there are only " +
                                       std::to_string(n) + " vertices");
      if (g.a == g.b) input_error(seg_line(s), segment(s) + " has zero length: both ends are " + vertex(g.a));
      if (p_.points[g.a] == p_.points[g.b])
        input_error(seg_line(s), segment(s) + " has zero length: its ends, " + vertex(g.a) + " and " + vertex(g.b) +
                                     ", are the same point " + at(p_.points[g.a]));
    }
  }

  // Exact duplicates found by sorting (no hashing of doubles: -0 and +0 are the same point and sort together).
  void merge_duplicate_vertices() {
    const size_t n = p_.points.size();
    const auto& pts = p_.points;
    // Sort copies of the coordinates, not indices into them: far fewer cache misses for millions of points.
    struct Key {
      double x, y;
      uint32_t i;
    };
    std::vector<Key> keys(n);
    for (uint32_t i = 0; i < n; ++i) keys[i] = {pts[i].x, pts[i].y, i};
    std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
      if (a.x != b.x) return a.x < b.x;
      if (a.y != b.y) return a.y < b.y;
      return a.i < b.i;
    });
    std::vector<uint32_t> first(n);
    bool any = false;
    for (size_t k = 0; k < n; ++k) {
      const uint32_t i = keys[k].i;
      const bool same = k > 0 && keys[k - 1].x == keys[k].x && keys[k - 1].y == keys[k].y;
      first[i] = same ? first[keys[k - 1].i] : i;
      any |= first[i] != i;
    }
    if (!any) return;

    std::vector<char> keep(n);
    std::vector<uint32_t> renumber(n);
    uint32_t next = 0;
    for (uint32_t i = 0; i < n; ++i) {
      keep[i] = first[i] == i;
      if (keep[i]) renumber[i] = next++;
    }
    {
      Warnings w(warnings_, "duplicate vertices removed");
      for (uint32_t i = 0; i < n; ++i) {
        if (keep[i]) continue;
        renumber[i] = renumber[first[i]];
        w.add([&] {
          return where(point_line(i)) + ": " + vertex(i) + " duplicates " + vertex(first[i]) + paren(point_line(first[i])) +
                 " at " + at(pts[i]) + ": removed (segments use " + vertex(first[i]) +
                 "; the vertices after it are renumbered)";
        });
      }
    }
    for (Segment& s : p_.segments) {
      s.a = renumber[s.a];
      s.b = renumber[s.b];
    }
    compact(p_.points, keep);
    compact(p_.point_markers, keep);
    compact(p_.point_attrs, keep);
    compact(p_.point_lines, keep);
    compact(point_orig_, keep);
  }

  void check_not_collinear() const {
    const auto& pts = p_.points;
    const std::string where_all = where({p_.source, 0});
    if (pts.size() < 3)
      throw InputError(where_all + ": the input has only " + std::to_string(pts.size()) +
                       " distinct vertices: at least 3 non-collinear vertices are needed");
    // Vertices are distinct now, so pts[0] and pts[1] define a line.
    for (size_t i = 2; i < pts.size(); ++i)
      if (orient2d(pts[0], pts[1], pts[i]) != 0) return;
    throw InputError(where_all + ": all " + std::to_string(pts.size()) +
                     " distinct vertices lie on one line: at least 3 non-collinear vertices are needed");
  }

  void drop_duplicate_segments() {
    auto& segs = p_.segments;
    const size_t n = segs.size();
    auto key = [&](uint32_t s) {
      return std::pair(std::min(segs[s].a, segs[s].b), std::max(segs[s].a, segs[s].b));
    };
    std::vector<uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](uint32_t i, uint32_t j) {
      const auto ki = key(i), kj = key(j);
      return ki != kj ? ki < kj : i < j;
    });
    std::vector<char> keep(n, 1);
    bool any = false;
    {
      Warnings w(warnings_, "duplicate segments dropped");
      uint32_t kept = 0;
      for (size_t k = 0; k < n; ++k) {
        const uint32_t s = order[k];
        if (k > 0 && key(order[k - 1]) == key(s)) {
          keep[s] = 0;
          any = true;
          w.add([&] {
            return where(seg_line(s)) + ": " + segment(s) + " duplicates " + segment(kept) + paren(seg_line(kept)) +
                   ": dropped";
          });
        } else {
          kept = s;
        }
      }
    }
    if (!any) return;
    compact(segs, keep);
    compact(p_.segment_lines, keep);
    compact(seg_orig_, keep);
  }

  // Collinear points p, q on the same side of v (exact: along a non-vertical line the x order is the order).
  static bool same_side(Vec2 v, Vec2 p, Vec2 q) {
    if (v.x != p.x) return (p.x > v.x) == (q.x > v.x);
    return (p.y > v.y) == (q.y > v.y);
  }

  enum class Clash { kNone, kOverlap, kCross };

  // How two distinct, non-degenerate segments meet, from the exact orientation of their ends. Touching at an
  // endpoint, or an endpoint on the other's interior (a vertex-on-segment hit, repaired separately), is kNone.
  Clash classify(const Segment& s, const Segment& t) const {
    const auto& pts = p_.points;
    const Vec2 a = pts[s.a], b = pts[s.b], c = pts[t.a], d = pts[t.b];
    const bool share = s.a == t.a || s.a == t.b || s.b == t.a || s.b == t.b;
    if (share) {
      // Both end at v; they can only meet again by running along the same ray.
      const uint32_t v = (s.a == t.a || s.a == t.b) ? s.a : s.b;
      const Vec2 vs = pts[v], os = pts[s.a == v ? s.b : s.a], ot = pts[t.a == v ? t.b : t.a];
      return orient2d(vs, os, ot) == 0 && same_side(vs, os, ot) ? Clash::kOverlap : Clash::kNone;
    }
    const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
    if (o1 * o2 > 0) return Clash::kNone;
    const int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
    if (o1 == 0 && o2 == 0) {
      // All four collinear: compare the intervals along the line. Touching at a single point would mean a
      // shared (deduplicated) vertex, excluded above, so any contact is an overlap of positive length.
      const bool vertical = a.x == b.x;
      auto k = [&](Vec2 q) { return vertical ? q.y : q.x; };
      const double lo = std::max(std::min(k(a), k(b)), std::min(k(c), k(d)));
      const double hi = std::min(std::max(k(a), k(b)), std::max(k(c), k(d)));
      return lo <= hi ? Clash::kOverlap : Clash::kNone;
    }
    return o1 * o2 < 0 && o3 * o4 < 0 ? Clash::kCross : Clash::kNone;
  }

  // Returns whether crossings were split (and the pieces need another look).
  bool check_intersections_and_split(bool split_crossings) {
    auto& segs = p_.segments;
    const auto& pts = p_.points;
    const SegmentGrid grid(pts, segs);

    // Pass 1: input vertices exactly on a segment's interior. Each vertex is in one cell, so each
    // (segment, vertex) pair is met at most once.
    std::vector<std::pair<uint32_t, uint32_t>> hits;  // (segment, vertex)
    for (uint32_t c = 0; c < grid.num_cells(); ++c) {
      const auto cell_pts = grid.points_in(c);
      if (cell_pts.empty()) continue;
      for (uint32_t s : grid.segments_in(c)) {
        const Vec2 a = pts[segs[s].a], b = pts[segs[s].b];
        const double xlo = std::min(a.x, b.x), xhi = std::max(a.x, b.x);
        const double ylo = std::min(a.y, b.y), yhi = std::max(a.y, b.y);
        for (uint32_t v : cell_pts) {
          if (v == segs[s].a || v == segs[s].b) continue;
          const Vec2 q = pts[v];
          // Inside the closed bounding box and collinear means on the closed segment; distinct from the ends.
          if (q.x < xlo || q.x > xhi || q.y < ylo || q.y > yhi) continue;
          if (orient2d(a, b, q) == 0) hits.emplace_back(s, v);
        }
      }
    }
    std::sort(hits.begin(), hits.end());
    std::vector<uint32_t> hit_start(segs.size() + 1, 0);
    for (const auto& h : hits) ++hit_start[h.first + 1];
    for (size_t s = 0; s < segs.size(); ++s) hit_start[s + 1] += hit_start[s];
    auto on = [&](uint32_t s) {
      return std::span(hits.data() + hit_start[s], hits.data() + hit_start[s + 1]);
    };

    // Pass 2: pairs of segments sharing a cell. The smallest offending pair is reported so the message does not
    // depend on the grid.
    std::pair<uint32_t, uint32_t> worst{UINT32_MAX, UINT32_MAX};
    Clash worst_kind = Clash::kNone;
    std::vector<std::pair<uint32_t, uint32_t>> crossings;  // to split, when allowed
    for (uint32_t c = 0; c < grid.num_cells(); ++c) {
      const auto cell = grid.segments_in(c);
      for (size_t i = 0; i < cell.size(); ++i) {
        for (size_t j = i + 1; j < cell.size(); ++j) {
          const uint32_t s = std::min(cell[i], cell[j]), t = std::max(cell[i], cell[j]);
          if (std::pair(s, t) >= worst) continue;
          Clash k = classify(segs[s], segs[t]);
          if (k == Clash::kCross && shares_hit(on(s), on(t))) k = Clash::kNone;  // both split at that vertex
          if (k == Clash::kCross && split_crossings) {
            crossings.emplace_back(s, t);
          } else if (k != Clash::kNone) {
            worst = {s, t};
            worst_kind = k;
          }
        }
      }
    }
    if (worst_kind != Clash::kNone) {
      const auto [s, t] = worst;
      if (worst_kind == Clash::kCross)
        input_error(seg_line(s), segment(s) + " crosses " + segment(t) + paren(seg_line(t)) +
                                     " at a point interior to both");
      input_error(seg_line(s), segment(s) + " overlaps " + segment(t) + paren(seg_line(t)) +
                                   ": they are collinear and share more than a point");
    }
    const uint32_t first_new = static_cast<uint32_t>(p_.points.size());
    if (!crossings.empty()) add_crossing_vertices(crossings, hits, hit_start);
    if (!hits.empty()) split(hit_start, hits, first_new);
    return !crossings.empty();
  }

  // Each crossing point becomes a vertex (one per distinct point: several segments may cross at one point) and a
  // split of both segments; hits and hit_start are rebuilt with them.
  void add_crossing_vertices(std::vector<std::pair<uint32_t, uint32_t>>& crossings,
                             std::vector<std::pair<uint32_t, uint32_t>>& hits, std::vector<uint32_t>& hit_start) {
    std::sort(crossings.begin(), crossings.end());
    crossings.erase(std::unique(crossings.begin(), crossings.end()), crossings.end());
    std::map<std::pair<double, double>, uint32_t> at_point;
    for (uint32_t v = 0; v < p_.points.size(); ++v) at_point.emplace(std::pair(p_.points[v].x, p_.points[v].y), v);
    Warnings w(warnings_, "segment crossings split");
    for (const auto& st : crossings) {
      const uint32_t s = st.first, t = st.second;  // plain names: the warning's lambda captures them (clang 14
                                                   // cannot capture structured bindings)
      const Segment g = p_.segments[s], h = p_.segments[t];
      Vec2 q;
      if (!crossing_point(p_.points[g.a], p_.points[g.b], p_.points[h.a], p_.points[h.b], q))
        input_error(seg_line(s), segment(s) + " crosses " + segment(t) + paren(seg_line(t)) +
                                     " at a point interior to both that doubles cannot place between their ends "
                                     "(nearly parallel segments)");
      auto [it, fresh] = at_point.emplace(std::pair(q.x, q.y), 0u);
      if (fresh) {
        it->second = add_crossing_vertex(p_, s, q);
        point_orig_.push_back(static_cast<uint32_t>(point_orig_.size()));
      }
      hits.emplace_back(s, it->second);
      hits.emplace_back(t, it->second);
      w.add([&] {
        return where(seg_line(s)) + ": " + segment(s) + " crosses " + segment(t) + paren(seg_line(t)) + " at " +
               at(q) + ": both split there, as Triangle does";
      });
    }
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    std::fill(hit_start.begin(), hit_start.end(), 0u);
    for (const auto& x : hits) ++hit_start[x.first + 1];
    for (size_t i = 0; i + 1 < hit_start.size(); ++i) hit_start[i + 1] += hit_start[i];
  }

  static bool shares_hit(std::span<const std::pair<uint32_t, uint32_t>> a,
                         std::span<const std::pair<uint32_t, uint32_t>> b) {
    // Both sorted by vertex (hits are sorted by (segment, vertex)).
    size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
      if (a[i].second == b[j].second) return true;
      a[i].second < b[j].second ? ++i : ++j;
    }
    return false;
  }

  // Replaces each hit segment by the chain through its interior vertices, in place so that the order of the
  // other segments (and their ids) is kept.
  // Vertices from first_new on were made at crossings: they have their own warning.
  void split(const std::vector<uint32_t>& hit_start, const std::vector<std::pair<uint32_t, uint32_t>>& hits,
             uint32_t first_new) {
    const auto& pts = p_.points;
    const auto& old = p_.segments;
    const bool lines = p_.segment_lines.size() == old.size();
    std::vector<Segment> out;
    std::vector<SourceLine> out_lines;
    std::vector<uint32_t> out_orig;
    out.reserve(old.size() + hits.size());
    Warnings w(warnings_, "segments split at a vertex");
    std::vector<uint32_t> chain;
    for (uint32_t s = 0; s < old.size(); ++s) {
      const Segment g = old[s];
      chain.clear();
      for (uint32_t k = hit_start[s]; k < hit_start[s + 1]; ++k) chain.push_back(hits[k].second);
      // Order the interior vertices from a to b along the segment's major coordinate (exact comparisons).
      const Vec2 a = pts[g.a], b = pts[g.b];
      const bool use_x = a.x != b.x;
      const bool up = use_x ? a.x < b.x : a.y < b.y;
      std::sort(chain.begin(), chain.end(), [&](uint32_t u, uint32_t v) {
        const double ku = use_x ? pts[u].x : pts[u].y, kv = use_x ? pts[v].x : pts[v].y;
        return up ? ku < kv : ku > kv;
      });
      for (uint32_t v : chain)
        if (v < first_new)
          w.add([&] {
          return where(seg_line(s)) + ": " + segment(s) + " passes through " + vertex(v) + paren(point_line(v)) +
                 " at " + at(pts[v]) + ": split there";
        });
      uint32_t from = g.a;
      chain.push_back(g.b);
      for (uint32_t v : chain) {
        out.push_back({from, v, g.marker});
        if (lines) out_lines.push_back(p_.segment_lines[s]);
        out_orig.push_back(seg_orig_[s]);
        from = v;
      }
    }
    p_.segments = std::move(out);
    if (lines) p_.segment_lines = std::move(out_lines);
    seg_orig_ = std::move(out_orig);
  }

  Pslg& p_;
  std::vector<std::string>& warnings_;
  int base_ = 0;  // added to 0-based indices to get the user's numbers
  std::vector<uint32_t> point_orig_, seg_orig_;
  bool split_crossings_ = true;
};

}  // namespace

void validate_pslg(Pslg& pslg, std::vector<std::string>& warnings, const ValidateOptions& opt) {
  Validator(pslg, warnings, opt.split_crossings).run();
}

// (Validator::run leaves seg_orig_ in Pslg::segment_origin.)

}  // namespace gdmr
