#include "io/segment_crossings.h"

#include <algorithm>

#include "core/geometry.h"
#include "core/predicates.h"

namespace gdmr {

bool crossing_point(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Vec2& p) {
  const Vec2 ab = b - a, cd = d - c;
  const double den = cross(ab, cd);
  if (den == 0) return false;
  const double t = cross(c - a, cd) / den;
  p = {a.x + t * ab.x, a.y + t * ab.y};
  // a, c, b, d is a convex quadrilateral (the diagonals cross); p must be strictly inside it.
  const int o = orient2d(a, c, p);
  return o != 0 && orient2d(c, b, p) == o && orient2d(b, d, p) == o && orient2d(d, a, p) == o;
}

uint32_t add_crossing_vertex(Pslg& pslg, uint32_t s, Vec2 p) {
  const Segment g = pslg.segments[s];
  const uint32_t v = static_cast<uint32_t>(pslg.points.size());
  if (pslg.point_markers.size() == pslg.points.size()) pslg.point_markers.push_back(0);
  if (pslg.point_lines.size() == pslg.points.size())
    pslg.point_lines.push_back(s < pslg.segment_lines.size() ? pslg.segment_lines[s] : SourceLine{});
  if (pslg.num_point_attrs > 0 && pslg.point_attrs.size() == pslg.points.size()) {
    const Vec2 a = pslg.points[g.a], b = pslg.points[g.b];
    const double len2 = dist2(a, b);
    const double t = len2 > 0 ? std::clamp(dot(p - a, b - a) / len2, 0.0, 1.0) : 0.0;
    std::vector<double> attrs(static_cast<size_t>(pslg.num_point_attrs), 0.0);
    const auto& fa = pslg.point_attrs[g.a];
    const auto& fb = pslg.point_attrs[g.b];
    for (size_t j = 0; j < attrs.size() && j < fa.size() && j < fb.size(); ++j) attrs[j] = (1 - t) * fa[j] + t * fb[j];
    pslg.point_attrs.push_back(std::move(attrs));
  }
  pslg.points.push_back(p);
  return v;
}

}  // namespace gdmr
