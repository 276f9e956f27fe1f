// Floating-point constructions and measures: shaders/geometry.glsl, which is core/geometry.h, expression for
// expression (and, with --fmad=false, rounding for rounding), so the points the device constructs are the host's.
#pragma once

namespace gdmr::cuda {

__device__ inline double2 sub(double2 a, double2 b) { return make_double2(a.x - b.x, a.y - b.y); }
__device__ inline double dist2(double2 a, double2 b) {
  const double2 d = sub(a, b);
  return d.x * d.x + d.y * d.y;
}
__device__ inline double cross2(double2 a, double2 b) { return a.x * b.y - a.y * b.x; }

__device__ inline double2 circumcenter(double2 a, double2 b, double2 c) {
  const double2 ba = sub(b, a), ca = sub(c, a);
  const double bl = ba.x * ba.x + ba.y * ba.y, cl = ca.x * ca.x + ca.y * ca.y;
  const double d = 0.5 / cross2(ba, ca);
  return make_double2(a.x + (ca.y * bl - ba.y * cl) * d, a.y + (ba.x * cl - ca.x * bl) * d);
}

// Squared edge lengths l[i] of edge i (v[i] -> v[i+1]) and the signed area.
struct Shape {
  double l0, l1, l2, area;
};
__device__ inline Shape tri_shape(double2 a, double2 b, double2 c) {
  Shape s;
  s.l0 = dist2(a, b);
  s.l1 = dist2(b, c);
  s.l2 = dist2(c, a);
  s.area = 0.5 * cross2(sub(b, a), sub(c, a));
  return s;
}
__device__ inline double shortest2(const Shape& s) { return fmin(s.l0, fmin(s.l1, s.l2)); }
// (R / shortest edge)^2 from dimensionless factors (no overflow far from unit scale).
__device__ inline double radius_edge2(const Shape& s) {
  const double a4 = 4.0 * s.area;
  return (s.l0 / a4) * (s.l1 / a4) * (s.l2 / shortest2(s));
}
__device__ inline double quality(const Shape& s) { return 6.928203230275509 * s.area / (s.l0 + s.l1 + s.l2); }

// Is p strictly inside the diametral circle of (a, b)?
__device__ inline bool encroaches(double2 a, double2 b, double2 p) {
  const double2 u = sub(a, p), v = sub(b, p);
  return u.x * v.x + u.y * v.y < 0.0;
}

}  // namespace gdmr::cuda
