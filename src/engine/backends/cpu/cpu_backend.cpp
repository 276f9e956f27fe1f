// The serial reference backend: every pass as a plain loop over the host mesh. It is the paper's "serial"
// counterpart and the oracle the GPU passes are tested against.
#include <algorithm>
#include <cmath>

#include "backends/cpu/locate.h"
#include "core/geometry.h"
#include "core/mesh_ops.h"
#include "refine/backend.h"
#include "refine/rule_params.h"
#include "refine/segment_rules.h"
#include "refine/sizing_field.h"
#include "refine/triangle_bounds.h"

namespace gdmr {
namespace {

class CpuBackend final : public Backend {
 public:
  std::string name() const override { return "cpu"; }

  void load(Mesh& mesh, const RefineOptions& opt) override {
    m_ = &mesh;
    opt_ = opt;
    flags_ = small_angle_flags(mesh, opt.shell_angle_deg);
    rules_ = rule_params(opt);
    dirty_.clear();
  }

  void classify_segments(CandidateSet& out) override {
    const Mesh& m = *m_;
    next_round();
    for (uint32_t t = 0; t < m.num_triangles(); ++t) {
      for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t e = GDMR_EDGE_REF(t, i), tw = m.twin(e);
        if (m.seg(e) == GDMR_NONE || (tw != GDMR_NONE && tw < e)) continue;  // each subsegment once
        const Vec2 a = m.points[m.org(e)], b = m.points[m.dst(e)];
        const bool hit = encroaches(a, b, m.points[m.apex(e)], rules_.lens) ||
                         (tw != GDMR_NONE && encroaches(a, b, m.points[m.apex(tw)], rules_.lens));
        if (hit) add_split(e, out);
      }
    }
  }

  TriangleCensus classify_triangles(CandidateSet& out) override { return scan(&out); }
  TriangleCensus census() override { return scan(nullptr); }

  void insert(const CandidateSet& set, std::span<const uint32_t> winners) override {
    Mesh& m = *m_;
    for (uint32_t w : winners) {
      const Candidate& c = set.cands[w];
      const uint32_t p = m.num_vertices();
      m.points.push_back(c.point);
      if (c.loc == GDMR_LOC_IN_TRIANGLE) {
        m.vert_kind.push_back(GDMR_VERT_FREE);
        split_triangle(m, c.where, p, dirty_);
      } else {
        const uint32_t s = m.seg(c.where);
        m.vert_kind.push_back(s == GDMR_NONE ? GDMR_VERT_FREE : s);
        split_edge(m, c.where, p, dirty_);
      }
    }
  }

  uint64_t flip() override {
    uint64_t flips = 0;
    while (!dirty_.empty()) {
      const uint32_t e = dirty_.back();
      dirty_.pop_back();
      if (!edge_needs_flip(*m_, e)) continue;
      flip_edge(*m_, e, dirty_);
      ++flips;
    }
    return flips;
  }

  void fetch(Mesh&) override {}  // refined in place
  uint32_t num_triangles() const override { return m_->num_triangles(); }
  uint32_t num_vertices() const override { return m_->num_vertices(); }

 private:
  void next_round() {
    const size_t n = m_->num_triangles();
    if (split_stamp_.size() < 4 * n) split_stamp_.resize(6 * n, 0);
    if (++round_ == 0) {
      std::fill(split_stamp_.begin(), split_stamp_.end(), 0);
      round_ = 1;
    }
  }

  bool splittable(uint32_t e) const {
    if (opt_.no_boundary_steiner >= 2) return false;
    return !(opt_.no_boundary_steiner == 1 && m_->twin(e) == GDMR_NONE);
  }

  // A split candidate for subsegment e, once per classify pass whichever side asks. It is built from the
  // canonical (smaller) edge reference so that every backend emits the identical candidate.
  void add_split(uint32_t edge, CandidateSet& out) {
    const Mesh& m = *m_;
    if (!splittable(edge)) return;
    const uint32_t tw0 = m.twin(edge);
    const uint32_t e = tw0 != GDMR_NONE && tw0 < edge ? tw0 : edge;
    if (split_stamp_[e] == round_) return;
    split_stamp_[e] = round_;
    const uint32_t tw = m.twin(e);
    const uint32_t a = m.org(e), b = m.dst(e), s = m.seg(e);
    const Vec2 p = split_point(m, opt_.concentric_shells, e);
    if (p == m.points[a] || p == m.points[b]) return;  // below floating-point resolution: cannot split
    if (!split_keeps_orientation(m, e, p)) return;      // rounded too far off the edge: cannot split either
    Candidate c;
    c.point = p;
    c.kind = GDMR_CAND_SPLIT_SEGMENT;
    c.loc = GDMR_LOC_ON_EDGE;
    c.where = e;
    c.source = e;
    c.segment = s;
    c.priority = dist2(m.points[a], m.points[b]);
    const uint32_t seeds[2] = {GDMR_EDGE_TRI(e), tw == GDMR_NONE ? GDMR_NONE : GDMR_EDGE_TRI(tw)};
    push_footprint(c, seeds, tw == GDMR_NONE ? 1 : 2, out, rules_.lens);
  }

  // rings: the graded order's spacing (add_rings), for triangles' points only.
  void push_footprint(Candidate& c, const uint32_t* seeds, int n, CandidateSet& out, double lens, uint32_t rings = 0) {
    c.fp_begin = static_cast<uint32_t>(out.footprint.size());
    next_cavity_round();
    enc_.clear();
    cavity(*m_, c.point, seeds, n, out.footprint, enc_, cavity_stamp_, cavity_round_, lens);
    if (rings > 0) add_rings(*m_, rings, c.fp_begin, out.footprint, cavity_stamp_, cavity_round_);
    c.fp_count = static_cast<uint32_t>(out.footprint.size()) - c.fp_begin;
    c.new_triangles = c.loc == GDMR_LOC_ON_EDGE && m_->twin(c.where) == GDMR_NONE ? 1 : 2;
    out.cands.push_back(c);
  }

  void next_cavity_round() {
    ++cavity_round_;
    if (cavity_stamp_.size() < m_->num_triangles()) cavity_stamp_.resize(m_->num_triangles() * 2, 0);
    if (cavity_round_ == 0) {
      std::fill(cavity_stamp_.begin(), cavity_stamp_.end(), 0);
      cavity_round_ = 1;
    }
  }

  // The star of point x placed from poor triangle t (rules_math.h star_edge over its cavity's boundary); false when
  // x cannot be placed there (beyond or on a subsegment, encroaching a splittable one, a cavity past
  // GDMR_STAR_MAX_CAVITY, or a star turned inside out).
  bool star_of(uint32_t t, Vec2 x, StarScore& s) {
    const Mesh& m = *m_;
    const Location loc = locate_from(m, t, x);
    uint32_t seeds[2] = {loc.where, GDMR_NONE};
    int ns = 1;
    if (loc.kind == Location::kOnEdge && m.seg(loc.where) == GDMR_NONE) {
      seeds[0] = GDMR_EDGE_TRI(loc.where);
      seeds[1] = GDMR_EDGE_TRI(m.twin(loc.where));
      ns = 2;
    } else if (loc.kind != Location::kInTriangle) {
      return false;
    }
    next_cavity_round();
    star_fp_.clear();
    enc_.clear();
    cavity(m, x, seeds, ns, star_fp_, enc_, cavity_stamp_, cavity_round_, rules_.lens, GDMR_STAR_MAX_CAVITY + 1);
    if (star_fp_.size() > GDMR_STAR_MAX_CAVITY) return false;
    for (uint32_t e : enc_)
      if (splittable(e)) return false;
    s = star_begin();
    for (uint32_t u : star_fp_)
      for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t e = GDMR_EDGE_REF(u, i), tw = m.twin(e);
        if (m.seg(e) == GDMR_NONE && tw != GDMR_NONE && cavity_stamp_[GDMR_EDGE_TRI(tw)] == cavity_round_) continue;
        s = star_edge(s, m.points[m.org(e)], m.points[m.dst(e)], x, rules_.ratio_bound2);
      }
    return s.ok != 0;
  }

  // The star search of rules_math.h: the off-centre `base` unless a candidate's star is better; n = -1 is the
  // off-centre, which ends the search when its star is good (shaders/star_search.glsl, the same loop).
  Vec2 star_search(uint32_t t, Vec2 a, Vec2 b, Vec2 c, Shape sh, Vec2 base) {
    const double short2 = shortest2(sh);
    StarScore best = star_begin();
    bool have = false;
    Vec2 point = base;
    for (int n = -1; n < GDMR_STAR_CANDIDATES; ++n) {
      if (n == GDMR_STAR_SHIFTS) continue;  // the off-centre, tried first
      const Vec2 x = n < 0 ? base : star_candidate(a, b, c, base, n);
      StarScore s;
      const bool placed = star_of(t, x, s);
      if (n < 0 && placed && star_good(s, rules_.ratio_bound2, short2)) return base;
      if (placed && (!have || star_better(s, best, short2))) {
        best = s;
        point = x;
        have = true;
      }
    }
    return point;
  }

  double area_bound(uint32_t t, Vec2 a, Vec2 b, Vec2 c) const {
    return triangle_area_bound(opt_, *m_, m_->tri_region[t], a, b, c);
  }

  // Classify every triangle; with `out`, also turn each poor one into a candidate.
  TriangleCensus scan(CandidateSet* out) {
    const Mesh& m = *m_;
    TriangleCensus cs;
    cs.triangles = m.num_triangles();
    if (out) next_round();
    double qsum = 0;
    const uint32_t n = m.num_triangles();
    for (uint32_t t = 0; t < n; ++t) {
      const Vec2 a = m.points[m.v(t, 0)], b = m.points[m.v(t, 1)], c = m.points[m.v(t, 2)];
      const TriangleShape sh = shape(a, b, c);
      qsum += sh.quality();
      const double re2 = sh.radius_edge2();
      const double amax = area_bound(t, a, b, c);
      const bool bad_angle = re2 > rules_.ratio_bound2;
      const bool bad_area = amax > 0 && sh.area > amax;
      if (!bad_angle && !bad_area) continue;
      if (!bad_area && exempt_small_angle(m, flags_, t)) {
        ++cs.exempt;
        continue;
      }
      ++cs.poor;
      if (bad_area) ++cs.poor_area;
      cs.worst_ratio = std::max(cs.worst_ratio, std::sqrt(re2));
      if (!out || below_resolution(a, b, c, sh.rules())) continue;
      Candidate k;
      k.kind = GDMR_CAND_CIRCUMCENTER;
      k.point = steiner_point(a, b, c, rules_.off_constant);
      if (rules_.star_search && bad_angle && !bad_area) k.point = star_search(t, a, b, c, sh.rules(), k.point);
      k.source = t;
      k.priority = triangle_priority(rules_.graded, bad_angle, bad_area, re2, rules_.ratio_bound2, sh.rules(), amax);
      const Location loc = locate_from(m, t, k.point);
      uint32_t seeds[2];
      int ns = 1;
      switch (loc.kind) {
        case Location::kBlocked:  // the point lies beyond a subsegment: split that instead
          ++cs.rejected;
          add_split(loc.where, *out);
          continue;
        case Location::kLost:
        case Location::kOnVertex:
          continue;
        case Location::kOnEdge:
          if (m.seg(loc.where) != GDMR_NONE) {
            ++cs.rejected;
            add_split(loc.where, *out);
            continue;
          }
          k.loc = GDMR_LOC_ON_EDGE;
          seeds[0] = GDMR_EDGE_TRI(loc.where);
          seeds[1] = GDMR_EDGE_TRI(m.twin(loc.where));
          ns = 2;
          break;
        case Location::kInTriangle:
          k.loc = GDMR_LOC_IN_TRIANGLE;
          seeds[0] = loc.where;
          break;
      }
      k.where = loc.where;
      const size_t mark = out->footprint.size();
      // The point of a triangle that is too large is held to the diametral circle, not the lens: area refinement
      // fills the domain with points, and lens-allowed ones next to subsegments that are split later leave
      // skinny triangles there that feed on themselves at high angle bounds (Triangle deletes such points).
      push_footprint(k, seeds, ns, *out, bad_area ? 0.0 : rules_.lens, rules_.graded ? GDMR_GRADED_RINGS : 0);
      // A Steiner point that encroaches a splittable subsegment is rejected; the subsegment is split instead.
      uint32_t split = GDMR_NONE;
      for (uint32_t e : enc_)
        if (splittable(e)) {
          split = e;
          break;
        }
      if (split != GDMR_NONE) {
        out->cands.pop_back();
        out->footprint.resize(mark);
        ++cs.rejected;
        add_split(split, *out);
      }
    }
    cs.mean_quality = n ? qsum / n : 0;
    return cs;
  }

  Mesh* m_ = nullptr;
  RefineOptions opt_;
  std::vector<uint32_t> flags_;
  RuleParams rules_;
  std::vector<uint32_t> dirty_;
  std::vector<uint32_t> split_stamp_, cavity_stamp_, enc_, star_fp_;  // per edge slot / per triangle round stamps
  uint32_t round_ = 0, cavity_round_ = 0;
};

}  // namespace

std::unique_ptr<Backend> make_cpu_backend() { return std::make_unique<CpuBackend>(); }

}  // namespace gdmr
