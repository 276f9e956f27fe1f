/* Is a triangle poor, exempt or fine? The same tests as the serial reference's scan
 * (src/engine/backends/cpu/cpu_backend.cpp): the radius-edge bound, the global or regional area bound, and the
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

double area_bound(uint t) {
  double amax = pc.max_area;
  uint r = g_tri_region.v[t];
  if ((pc.flags & GDMR_PF_REGIONAL) != 0u && r != GDMR_NONE) {
    double rmax = g_regions.v[r].y;
    if (rmax > 0.0LF) amax = amax > 0.0LF ? min(amax, rmax) : rmax;
  }
  return amax;
}

TriStatus triangle_status(uint t) {
  TriStatus s;
  s.sh = tri_shape(P(tv(t, 0u)), P(tv(t, 1u)), P(tv(t, 2u)));
  s.re2 = radius_edge2(s.sh);
  s.amax = area_bound(t);
  s.bad_angle = s.re2 > pc.ratio_bound2;
  s.bad_area = s.amax > 0.0LF && s.sh.area > s.amax;
  s.status = TRI_FINE;
  if (s.bad_angle || s.bad_area) s.status = (!s.bad_area && exempt_small_angle(t, s.sh)) ? TRI_EXEMPT : TRI_POOR;
  return s;
}
