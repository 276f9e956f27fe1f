/* Floating-point constructions and measures, the same formulas as src/engine/core/geometry.h. */

double dist2(dvec2 a, dvec2 b) {
  dvec2 d = a - b;
  return d.x * d.x + d.y * d.y;
}
double cross2(dvec2 a, dvec2 b) { return a.x * b.y - a.y * b.x; }

dvec2 circumcenter(dvec2 a, dvec2 b, dvec2 c) {
  dvec2 ba = b - a, ca = c - a;
  double bl = ba.x * ba.x + ba.y * ba.y, cl = ca.x * ca.x + ca.y * ca.y;
  double d = 0.5LF / cross2(ba, ca);
  return dvec2(a.x + (ca.y * bl - ba.y * cl) * d, a.y + (ba.x * cl - ca.x * bl) * d);
}

/* Squared edge lengths l[i] of edge i (v[i] -> v[i+1]) and the signed area. */
struct Shape {
  double l0, l1, l2, area;
};
Shape tri_shape(dvec2 a, dvec2 b, dvec2 c) {
  Shape s;
  s.l0 = dist2(a, b);
  s.l1 = dist2(b, c);
  s.l2 = dist2(c, a);
  s.area = 0.5LF * cross2(b - a, c - a);
  return s;
}
double shortest2(Shape s) { return min(s.l0, min(s.l1, s.l2)); }
/* (R / shortest edge)^2 from dimensionless factors, as core/geometry.h (no overflow far from unit scale). */
double radius_edge2(Shape s) {
  double a4 = 4.0LF * s.area;
  return (s.l0 / a4) * (s.l1 / a4) * (s.l2 / shortest2(s));
}
double quality(Shape s) { return 6.928203230275509LF * s.area / (s.l0 + s.l1 + s.l2); }

/* Is p strictly inside the diametral circle of (a, b)? */
bool encroaches(dvec2 a, dvec2 b, dvec2 p) {
  dvec2 u = a - p, v = b - p;
  return u.x * v.x + u.y * v.y < 0.0LF;
}
