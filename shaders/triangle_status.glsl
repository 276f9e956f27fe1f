/* Is a triangle poor, exempt or fine? The same tests as the serial reference's scan
 * (src/engine/backends/cpu/cpu_backend.cpp): the radius-edge bound, the global, regional or sizing-field area bound, and the
 * small-input-angle exemption (for angle-only violations). */

#define TRI_FINE 0u
#define TRI_POOR 1u
#define TRI_EXEMPT 2u

struct TriStatus {
  Shape sh;
  double re2, amax;
  bool bad_angle, bad_area;
  uint status;
};

/* The sizing field at p: bilinear on the grid, clamped to it (refine/sizing_field.h's sizing_h, operation for
 * operation). */
double sizing_h(dvec2 p) {
  double nx = at_d(g_sizing, GDMR_SIZING_NX).v[0], ny = at_d(g_sizing, GDMR_SIZING_NY).v[0], inv = at_d(g_sizing, GDMR_SIZING_INV_SPACING).v[0];
  precise double fx = (p.x - at_d(g_sizing, GDMR_SIZING_X0).v[0]) * inv, fy = (p.y - at_d(g_sizing, GDMR_SIZING_Y0).v[0]) * inv;
  fx = fx < 0.0LF ? 0.0LF : (fx > nx - 1.0LF ? nx - 1.0LF : fx);
  fy = fy < 0.0LF ? 0.0LF : (fy > ny - 1.0LF ? ny - 1.0LF : fy);
  double ix = min(floor(fx), nx - 2.0LF), iy = min(floor(fy), ny - 2.0LF);
  precise double u = fx - ix, v = fy - iy;
  uint r = uint(nx), k = GDMR_SIZING_HEADER + uint(iy) * r + uint(ix);
  precise double lo = at_d(g_sizing, k).v[0] * (1.0LF - u) + at_d(g_sizing, k + 1u).v[0] * u;
  precise double hi = at_d(g_sizing, k + r).v[0] * (1.0LF - u) + at_d(g_sizing, k + r + 1u).v[0] * u;
  precise double h = lo * (1.0LF - v) + hi * v;
  return h;
}

/* The tightest of the global, regional and sizing-field bounds (<= 0: none), as the serial reference. */
double area_bound(uint t, dvec2 a, dvec2 b, dvec2 c) {
  double amax = pc.max_area;
  uint r = at_u(g_tri_region, t).v[0];
  if ((pc.flags & GDMR_PF_REGIONAL) != 0u && r != GDMR_NONE) {
    double rmax = at_d2(g_regions, r).v[0].y;
    if (rmax > 0.0LF) amax = amax > 0.0LF ? min(amax, rmax) : rmax;
  }
  if ((pc.flags & GDMR_PF_SIZING) != 0u) {
    precise dvec2 m = dvec2((a.x + b.x + c.x) / 3.0LF, (a.y + b.y + c.y) / 3.0LF);
    double h = sizing_h(m);
    precise double sz = GDMR_SIZING_AREA_FACTOR * h * h;
    amax = amax > 0.0LF ? min(amax, sz) : sz;
  }
  return amax;
}

TriStatus triangle_status(uint t) {
  TriStatus s;
  dvec2 a = P(tv(t, 0u)), b = P(tv(t, 1u)), c = P(tv(t, 2u));
  s.sh = tri_shape(a, b, c);
  s.re2 = radius_edge2(s.sh);
  s.amax = area_bound(t, a, b, c);
  s.bad_angle = s.re2 > pc.ratio_bound2;
  s.bad_area = s.amax > 0.0LF && s.sh.area > s.amax;
  s.status = TRI_FINE;
  if (s.bad_angle || s.bad_area) s.status = (!s.bad_area && exempt_small_angle(t, s.sh)) ? TRI_EXEMPT : TRI_POOR;
  return s;
}
