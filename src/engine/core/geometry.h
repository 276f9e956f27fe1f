// Floating-point constructions and measures (not topology: decisions use predicates.h).
#pragma once
#include <algorithm>
#include <cmath>

#include "pslg.h"
#include "rules_math.h"  // dist2, circumcenter, steiner_point, tri_shape, ...: shared with GLSL and CUDA

namespace gdmr {

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }

// Twice the signed area (positive for counter-clockwise).
inline double area2(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

// Squared lengths of the three edges: l[i] is edge i (v[i] -> v[i+1]); the host's richer view of rules_math.h's
// Shape (the checker and the statistics use its angle measures), with the same arithmetic.
struct TriangleShape {
  double l2[3];
  double area;  // positive for CCW
  double shortest2() const { return std::min({l2[0], l2[1], l2[2]}); }
  double longest2() const { return std::max({l2[0], l2[1], l2[2]}); }
  // Circumradius squared: R = abc / (4 A).
  double circumradius2() const { return (l2[0] / (4.0 * area)) * (l2[1] / (4.0 * area)) * l2[2]; }
  // Radius-edge ratio squared (R / shortest edge)^2 = l0 l1 l2 / (16 A^2 s); 1/(2 sin theta_min) for the ratio
  // itself. Formed from three dimensionless factors so it neither overflows nor underflows for coordinates far
  // from 1 (a product of three squared lengths does beyond about 1e+-51).
  double radius_edge2() const { return gdmr::radius_edge2(rules()); }
  Shape rules() const { return {l2[0], l2[1], l2[2], area}; }
  // Shape quality in [0, 1]: 4 sqrt(3) A / (l0^2 + l1^2 + l2^2); 1 for equilateral, 0 for degenerate.
  double quality() const { return gdmr::quality(rules()); }
  // Smallest angle in degrees, from the law of sines: sin(theta_min) = 2A / (longest-adjacent product) ...
  double min_angle_deg() const;
  double max_angle_deg() const;
};

inline TriangleShape shape(Vec2 a, Vec2 b, Vec2 c) {
  const Shape r = tri_shape(a, b, c);
  return {{r.l0, r.l1, r.l2}, r.area};
}

// Angle at a vertex opposite edge of squared length o between edges of squared length p, q (law of cosines).
inline double angle_deg(double o, double p, double q) {
  double c = (p + q - o) / (2.0 * std::sqrt(p * q));
  c = std::clamp(c, -1.0, 1.0);
  return std::acos(c) * 57.29577951308232;
}

inline double TriangleShape::min_angle_deg() const {
  // The smallest angle is opposite the shortest edge.
  int i = 0;
  for (int k = 1; k < 3; ++k)
    if (l2[k] < l2[i]) i = k;
  return angle_deg(l2[i], l2[(i + 1) % 3], l2[(i + 2) % 3]);
}
inline double TriangleShape::max_angle_deg() const {
  int i = 0;
  for (int k = 1; k < 3; ++k)
    if (l2[k] > l2[i]) i = k;
  return angle_deg(l2[i], l2[(i + 1) % 3], l2[(i + 2) % 3]);
}

}  // namespace gdmr
