#include "check/quality_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "refine/sizing_field.h"

namespace gdmr::checks {

// Segments incident to each vertex as an endpoint (CSR), for the small-angle exemption. Only vertices up to the
// highest endpoint id get an entry (the input vertices, normally): this is serial, and a 100M-triangle mesh has
// 50M vertices but a few thousand endpoints.
QualityChecks::QualityChecks(CheckContext& cx) : cx_(cx) {
  const Mesh& m = cx_.m;
  uint32_t nv = 0;
  for (const Segment& g : m.segments) nv = std::max({nv, g.a + 1, g.b + 1});  // ids < num_vertices (sizes())
  inc_start_.assign(static_cast<size_t>(nv) + 1, 0);
  for (const Segment& g : m.segments) {
    ++inc_start_[g.a + 1];
    ++inc_start_[g.b + 1];
  }
  for (uint32_t v = 0; v < nv; ++v) inc_start_[v + 1] += inc_start_[v];
  inc_.resize(inc_start_[nv]);
  std::vector<uint32_t> fill(inc_start_.begin(), inc_start_.end() - 1);
  for (uint32_t s = 0; s < m.segments.size(); ++s) {
    inc_[fill[m.segments[s].a]++] = s;
    inc_[fill[m.segments[s].b]++] = s;
  }
}

// The segments vertex v lies on: its own (vert_kind) for a Steiner point, those it ends for an input vertex.
void QualityChecks::segments_of(uint32_t v, std::vector<uint32_t>& out) const {
  out.clear();
  if (cx_.m.vert_kind[v] < cx_.m.segments.size()) out.push_back(cx_.m.vert_kind[v]);
  if (v + 1 < inc_start_.size())
    for (uint32_t k = inc_start_[v]; k < inc_start_[v + 1]; ++k) out.push_back(inc_[k]);
}

// The angle at p between segments s and r, which share p as an endpoint, in degrees.
double QualityChecks::angle_between(uint32_t s, uint32_t r, uint32_t p) const {
  const Mesh& m = cx_.m;
  const Segment& gs = m.segments[s];
  const Segment& gr = m.segments[r];
  const Vec2 o = m.points[p];
  const Vec2 u = m.points[gs.a == p ? gs.b : gs.a] - o;
  const Vec2 w = m.points[gr.a == p ? gr.b : gr.a] - o;
  return std::atan2(std::fabs(cross(u, w)), dot(u, w)) * 57.29577951308232;
}

// Small-input-angle exemption: some shortest edge of t joins a point on segment s to a point on segment r != s
// where s and r share an endpoint at which they meet below small_angle_deg. No Ruppert variant can fix such a
// triangle, so the refiner leaves it and the checker counts it separately.
bool QualityChecks::exempt(uint32_t t, const TriangleShape& sh, std::vector<uint32_t>& su,
                           std::vector<uint32_t>& sv) const {
  const Mesh& m = cx_.m;
  const double shortest = sh.shortest2();
  for (uint32_t i = 0; i < 3; ++i) {
    if (sh.l2[i] != shortest) continue;
    segments_of(m.tri_v[3 * t + i], su);
    segments_of(m.tri_v[3 * t + (i + 1) % 3], sv);
    for (uint32_t s : su)
      for (uint32_t r : sv) {
        if (s == r) continue;
        const Segment& gs = m.segments[s];
        const Segment& gr = m.segments[r];
        for (uint32_t p : {gs.a, gs.b})
          if ((p == gr.a || p == gr.b) && angle_between(s, r, p) < cx_.opt.small_angle_deg) return true;
      }
  }
  return false;
}

void QualityChecks::measure(uint32_t t, Vec2 pa, Vec2 pb, Vec2 pc, TriangleMeasures& c, Errors& err,
                            std::vector<uint32_t>& su, std::vector<uint32_t>& sv) const {
  const CheckOptions& opt = cx_.opt;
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

  if (opt.min_angle_deg > 0 && lo < opt.min_angle_deg - opt.angle_tol_deg) {
    if (exempt(t, sh, su, sv))
      ++c.exempt;
    else
      err.add(cx_.tri_name(t) + ": smallest angle " + fmt_num(lo) + " deg is below the bound " +
              fmt_num(opt.min_angle_deg));
  }
  if (opt.max_area > 0 || opt.regional_areas || opt.sizing) {
    double bound = opt.max_area > 0 ? opt.max_area : std::numeric_limits<double>::infinity();
    const Mesh& m = cx_.m;
    if (opt.regional_areas && t < m.tri_region.size()) {
      const uint32_t reg = m.tri_region[t];
      if (reg < m.regions.size() && m.regions[reg].max_area > 0) bound = std::min(bound, m.regions[reg].max_area);
    }
    if (opt.sizing) bound = std::min(bound, opt.sizing->area_bound(pa, pb, pc));
    if (sh.area > bound * (1 + opt.area_tol))
      err.add(cx_.tri_name(t) + ": area " + fmt_num(sh.area) + " exceeds the bound " + fmt_num(bound));
  }
}

void QualityChecks::merge(const TriangleMeasures& c) {
  total_.exempt += c.exempt;
  total_.min_ang = std::min(total_.min_ang, c.min_ang);
  total_.max_ang = std::max(total_.max_ang, c.max_ang);
  total_.max_re2 = std::max(total_.max_re2, c.max_re2);
  total_.min_area = std::min(total_.min_area, c.min_area);
  total_.max_area = std::max(total_.max_area, c.max_area);
  quality_sum_.add(c.quality_sum);
  total_.area.add(c.area);
  total_.counted += c.counted;
}

void QualityChecks::finish() {
  CheckReport& r = cx_.r;
  const CheckOptions& opt = cx_.opt;
  r.exempt_triangles += total_.exempt;
  if (total_.counted > 0) {
    r.min_angle_deg = total_.min_ang;
    r.max_angle_deg = total_.max_ang;
    r.max_radius_edge = std::sqrt(total_.max_re2);
    r.mean_quality = quality_sum_.value() / static_cast<double>(total_.counted);
    r.area = total_.area.value();
    r.min_area = total_.min_area;
    r.max_area_found = total_.max_area;
  }
  if (opt.expected_area > 0 &&
      !(std::fabs(r.area - opt.expected_area) <= opt.rel_area_tol * opt.expected_area + rounding_area_slack()))
    cx_.error("total area " + fmt_num(r.area) + " differs from the expected " + fmt_num(opt.expected_area) +
              " (relative " + fmt_num(std::fabs(r.area - opt.expected_area) / opt.expected_area) + ")");
}

// How far the total area may honestly drift from the input's: every Steiner point on a slanted segment is rounded
// to doubles, off the segment by up to the ulp term on_segment() allows, so the boundary may sweep that width
// along each segment's length. Negligible near the origin; it is what lets 1e9 + 1e-3 features pass.
double QualityChecks::rounding_area_slack() const {
  double slack = 0;
  for (const Segment& g : cx_.m.segments) {
    const Vec2 a = cx_.m.points[g.a], b = cx_.m.points[g.b];
    const double mag = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y)});
    slack += 8 * kEps * mag * std::sqrt(dist2(a, b));
  }
  return slack;
}

}  // namespace gdmr::checks
