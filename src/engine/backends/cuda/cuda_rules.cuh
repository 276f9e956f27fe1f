// Segment rules and triangle status: shaders/segment_rules.glsl and shaders/triangle_status.glsl (the same rules
// as refine/segment_rules.cpp and the serial reference's scan): split points (midpoint or concentric shell), the
// small-input-angle exemption, the -Y / -YY switches, and poor / exempt / fine.
#pragma once
#include "backends/cuda/cuda_geometry.cuh"
#include "backends/cuda/cuda_mesh.cuh"

namespace gdmr::cuda {

__device__ inline bool end_flag(const DeviceMesh& m, u32 s, u32 v, u32 bit_a, u32 bit_b) {
  const u32 f = m.seg_flags[s];
  return (m.segments[3u * s] == v && (f & bit_a) != 0u) || (m.segments[3u * s + 1u] == v && (f & bit_b) != 0u);
}
__device__ inline bool small_end(const DeviceMesh& m, u32 s, u32 v) {
  return end_flag(m, s, v, GDMR_SEG_SMALL_A, GDMR_SEG_SMALL_B);
}

// refine/segment_rules.h acute_ends: does subsegment e meet another subsegment at its org / dst inside one of its
// triangles (Triangle's "acute" end)?
__device__ inline void acute_ends(const DeviceMesh& m, u32 e, bool& at_a, bool& at_b) {
  const u32 t = DeviceMesh::e_tri(e), i = e & 3u;
  at_a = m.tri_seg[3u * t + (i + 2u) % 3u] != GDMR_NONE;
  at_b = m.tri_seg[3u * t + (i + 1u) % 3u] != GDMR_NONE;
  const u32 tw = m.e_twin(e);
  if (tw == GDMR_NONE) return;
  const u32 u = DeviceMesh::e_tri(tw), j = tw & 3u;
  at_a = at_a || m.tri_seg[3u * u + (j + 1u) % 3u] != GDMR_NONE;
  at_b = at_b || m.tri_seg[3u * u + (j + 2u) % 3u] != GDMR_NONE;
}

// Split point of subsegment edge e: a concentric shell from its acute end (dst when both), else the midpoint.
__device__ inline double2 split_point(const DeviceMesh& m, u32 e) {
  const u32 a = m.e_org(e), b = m.e_dst(e);
  const double2 pa = m.P(a), pb = m.P(b);
  if ((m.pc.flags & GDMR_PF_SHELLS) != 0u) {
    bool sa = false, sb = false;
    acute_ends(m, e, sa, sb);
    if (sa || sb) return sb ? shell_split_point(pb, pa) : shell_split_point(pa, pb);  // core/rules_math.h
  }
  return midpoint(pa, pb);
}

__device__ inline bool exempt_small_angle(const DeviceMesh& m, u32 t, const Shape& sh) {
  u32 e = 0u;
  double best = sh.l0;
  if (sh.l1 < best) {
    e = 1u;
    best = sh.l1;
  }
  if (sh.l2 < best) e = 2u;
  const u32 p = m.tv(t, e), q = m.tv(t, (e + 1u) % 3u);
  const u32 s1 = m.vert_kind[p], s2 = m.vert_kind[q];
  if (s1 >= m.pc.num_segments || s2 >= m.pc.num_segments || s1 == s2) return false;
  const u32 a1 = m.segments[3u * s1], b1 = m.segments[3u * s1 + 1u];
  const u32 a2 = m.segments[3u * s2], b2 = m.segments[3u * s2 + 1u];
  u32 v = GDMR_NONE;
  if ((a1 == a2 || a1 == b2) && small_end(m, s1, a1) && small_end(m, s2, a1)) v = a1;
  else if ((b1 == a2 || b1 == b2) && small_end(m, s1, b1) && small_end(m, s2, b1)) v = b1;
  if (v == GDMR_NONE) return false;
  return on_one_shell(m.P(p), m.P(q), m.P(v));  // only a pair on one concentric shell around v
}

// May subsegment edge e be split (the -Y / -YY switches)?
__device__ inline bool splittable(const DeviceMesh& m, u32 e) {
  if ((m.pc.flags & GDMR_PF_NO_SEGMENT) != 0u) return false;
  return !((m.pc.flags & GDMR_PF_NO_BOUNDARY) != 0u && m.e_twin(e) == GDMR_NONE);
}

enum : u32 { kTriFine = 0u, kTriPoor = 1u, kTriExempt = 2u };

struct TriStatus {
  Shape sh;
  double re2, amax;
  bool bad_angle, bad_area;
  u32 status;
};

// The sizing field at p: refine/sizing_field.h's sizing_h, operation for operation (no fma: --fmad=false).
__device__ inline double sizing_h(const double* g, double2 p) {
  const double nx = g[GDMR_SIZING_NX], ny = g[GDMR_SIZING_NY], inv = g[GDMR_SIZING_INV_SPACING];
  double fx = (p.x - g[GDMR_SIZING_X0]) * inv, fy = (p.y - g[GDMR_SIZING_Y0]) * inv;
  fx = fx < 0.0 ? 0.0 : (fx > nx - 1.0 ? nx - 1.0 : fx);
  fy = fy < 0.0 ? 0.0 : (fy > ny - 1.0 ? ny - 1.0 : fy);
  const double ix = fmin(floor(fx), nx - 2.0), iy = fmin(floor(fy), ny - 2.0);
  const double u = fx - ix, v = fy - iy;
  const size_t r = static_cast<size_t>(nx);
  const size_t k = GDMR_SIZING_HEADER + static_cast<size_t>(iy) * r + static_cast<size_t>(ix);
  const double lo = g[k] * (1.0 - u) + g[k + 1] * u, hi = g[k + r] * (1.0 - u) + g[k + r + 1] * u;
  return lo * (1.0 - v) + hi * v;
}

// The tightest of the global, regional and sizing-field bounds (<= 0: none), as the serial reference.
__device__ inline double area_bound(const DeviceMesh& m, u32 t, double2 a, double2 b, double2 c) {
  double amax = m.pc.max_area;
  const u32 r = m.tri_region[t];
  if ((m.pc.flags & GDMR_PF_REGIONAL) != 0u && r != GDMR_NONE) {
    const double rmax = m.regions[r].y;
    if (rmax > 0.0) amax = amax > 0.0 ? fmin(amax, rmax) : rmax;
  }
  if ((m.pc.flags & GDMR_PF_SIZING) != 0u) {
    const double2 cen = make_double2((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
    const double h = sizing_h(m.sizing, cen);
    const double sz = GDMR_SIZING_AREA_FACTOR * h * h;
    amax = amax > 0.0 ? fmin(amax, sz) : sz;
  }
  return amax;
}

__device__ inline TriStatus triangle_status(const DeviceMesh& m, u32 t) {
  TriStatus s;
  const double2 a = m.P(m.tv(t, 0u)), b = m.P(m.tv(t, 1u)), c = m.P(m.tv(t, 2u));
  s.sh = tri_shape(a, b, c);
  s.re2 = radius_edge2(s.sh);
  s.amax = area_bound(m, t, a, b, c);
  s.bad_angle = s.re2 > m.pc.ratio_bound2;
  s.bad_area = s.amax > 0.0 && s.sh.area > s.amax;
  s.status = kTriFine;
  if (s.bad_angle || s.bad_area) s.status = (!s.bad_area && exempt_small_angle(m, t, s.sh)) ? kTriExempt : kTriPoor;
  return s;
}

}  // namespace gdmr::cuda
