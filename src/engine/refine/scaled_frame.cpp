#include "refine/scaled_frame.h"

#include <algorithm>
#include <cmath>

#include "refine/sizing_field.h"

namespace gdmr {

ScaledFrame ScaledFrame::for_points(std::span<const Vec2> points) {
  double largest = 0;
  for (const Vec2& p : points) largest = std::max({largest, std::fabs(p.x), std::fabs(p.y)});
  if (largest == 0 || !std::isfinite(largest)) return {};
  const int e = std::ilogb(largest);  // largest = m 2^e, m in [1, 2)
  if (e >= -kWindowExponent && e < kWindowExponent) return {};
  return ScaledFrame(-e);
}

Vec2 ScaledFrame::to_frame(Vec2 p) const { return {std::ldexp(p.x, e_), std::ldexp(p.y, e_)}; }
Vec2 ScaledFrame::to_input(Vec2 p) const { return {std::ldexp(p.x, -e_), std::ldexp(p.y, -e_)}; }
double ScaledFrame::length_to_input(double l) const { return std::ldexp(l, -e_); }
double ScaledFrame::area_to_input(double a) const { return std::ldexp(a, -2 * e_); }
double ScaledFrame::bound_to_frame(double a) const { return a > 0 ? std::ldexp(a, 2 * e_) : a; }
double ScaledFrame::bound_to_input(double a) const { return a > 0 ? std::ldexp(a, -2 * e_) : a; }

void ScaledFrame::to_frame(Mesh& m) const {
  if (identity()) return;
  for (Vec2& p : m.points) p = to_frame(p);
  for (Region& r : m.regions) r.max_area = bound_to_frame(r.max_area);
}

void ScaledFrame::to_input(Mesh& m) const {
  if (identity()) return;
  for (Vec2& p : m.points) p = to_input(p);
  for (Region& r : m.regions) r.max_area = bound_to_input(r.max_area);
}

void ScaledFrame::to_frame(Pslg& p) const {
  if (identity()) return;
  for (Vec2& v : p.points) v = to_frame(v);
  for (Hole& h : p.holes) h.p = to_frame(h.p);
  for (Region& r : p.regions) {
    r.p = to_frame(r.p);
    r.max_area = bound_to_frame(r.max_area);
  }
}

void ScaledFrame::to_frame(RefineOptions& o) const {
  if (identity()) return;
  o.max_area = bound_to_frame(o.max_area);
  if (o.sizing) o.sizing = std::make_shared<const SizingGrid>(o.sizing->scaled(std::ldexp(1.0, e_)));
}

}  // namespace gdmr
