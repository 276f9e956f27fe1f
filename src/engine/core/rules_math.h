/* The pure math of the refinement rules, written once and compiled as C++ (the serial reference, the host), GLSL
 * (the Vulkan passes, through GL_GOOGLE_include_directive) and CUDA (host and device): edge lengths and the
 * triangle measures, the circumcentre and the off-centre, the encroachment test, the resolution limit. Buffer
 * access, atomics and dispatch stay in each language's pass code; only these formulas are shared, so a new rule is
 * written here once and every backend computes it operation for operation, which keeps the meshes bit-identical.
 *
 * Rules for this file: scalar arithmetic only (CUDA's double2 has no operators), every result through a
 * GDMR_PRECISE variable (GLSL `precise`: SPIR-V NoContraction, so no driver fuses a multiply and an add; the host
 * compiler and nvcc --fmad=false never fuse), constants that are not exact in single precision through the
 * GDMR_K_* macros (a GLSL literal without LF is a float), min/max as GDMR_MIN/GDMR_MAX (the same comparison in
 * every language). Topology never depends on these values: orientation and in-circle decisions use the exact
 * predicates (core/predicates.h, shaders/predicates.glsl, cuda_predicates.cuh), whose first stage, the double
 * filter, is here too (orient2d_filter, incircle_filter); each language keeps only its exact stage. */
#ifndef GDMR_RULES_MATH_H
#define GDMR_RULES_MATH_H

#if defined(VULKAN) || defined(GL_SPIRV) /* GLSL, compiled by glslang for Vulkan */
#define GDMR_FN
#define GDMR_REAL2 dvec2
#define GDMR_MAKE2(x, y) dvec2(x, y)
#define GDMR_PRECISE precise
#define GDMR_K_QUALITY 6.928203230275509LF     /* 4 sqrt(3) */
#define GDMR_K_RESOLUTION 5.684341886080802e-14LF /* 2^-44 */
#define GDMR_K_ONE 1.0LF
#define GDMR_K_SQRT_HALF 0.70710678118654752LF
#define GDMR_K_SHELL_TOLERANCE 1e-6LF
#define GDMR_K_HUGE 1e300LF
#define GDMR_K_EPS 1.1102230246251565e-16LF /* 2^-53 */
#define GDMR_SQRT(x) sqrt(x)
#define GDMR_FREXP(x, e) frexp(x, e)
#define GDMR_LDEXP(x, e) ldexp(x, e)
#else
#if defined(__CUDACC__)
#define GDMR_FN __host__ __device__ inline
#define GDMR_REAL2 double2
#define GDMR_MAKE2(x, y) make_double2(x, y)
#else
#include "pslg.h"
#define GDMR_FN inline
#define GDMR_REAL2 ::gdmr::Vec2
#define GDMR_MAKE2(x, y) ::gdmr::Vec2{x, y}
#endif
#define GDMR_PRECISE
#define GDMR_K_QUALITY 6.928203230275509
#define GDMR_K_RESOLUTION 0x1p-44
#define GDMR_K_ONE 1.0
#define GDMR_K_SQRT_HALF 0.70710678118654752
#define GDMR_K_SHELL_TOLERANCE 1e-6
#define GDMR_K_HUGE 1e300
#define GDMR_K_EPS 1.1102230246251565e-16 /* 2^-53 */
#if defined(__CUDACC__)
#define GDMR_SQRT(x) sqrt(x)
#define GDMR_FREXP(x, e) frexp(x, &(e))
#define GDMR_LDEXP(x, e) ldexp(x, e)
#else
#include <cmath>
#define GDMR_SQRT(x) std::sqrt(x)
#define GDMR_FREXP(x, e) std::frexp(x, &(e))
#define GDMR_LDEXP(x, e) std::ldexp(x, e)
#endif
#endif
#define GDMR_MIN(a, b) ((a) < (b) ? (a) : (b))
#define GDMR_MAX(a, b) ((a) > (b) ? (a) : (b))
#define GDMR_ABS(a) ((a) < 0.0 ? -(a) : (a))
/* The filters' error bounds: Shewchuk 1997's ccwerrboundA and iccerrboundA with epsilon = 2^-53. */
#define GDMR_K_ORIENT_BOUND ((3.0 * GDMR_K_ONE + 16.0 * GDMR_K_EPS) * GDMR_K_EPS)
#define GDMR_K_INCIRCLE_BOUND ((10.0 * GDMR_K_ONE + 96.0 * GDMR_K_EPS) * GDMR_K_EPS)

#ifdef __cplusplus
namespace gdmr {
#endif

/* Squared edge lengths of a triangle (l0: v0 -> v1, l1: v1 -> v2, l2: v2 -> v0) and its signed area (positive
 * for counter-clockwise). */
struct Shape {
  double l0, l1, l2, area;
};

/* The double filter of orient2d: +1 / -1 when the forward error bound certifies the sign of
 * (a - c) x (b - c), 0 when it cannot (the exact stage must decide). The bound holds only for the plainly rounded
 * evaluation, hence GDMR_PRECISE (no fused multiply-add anywhere). */
GDMR_FN int orient2d_filter(GDMR_REAL2 a, GDMR_REAL2 b, GDMR_REAL2 c) {
  GDMR_PRECISE double l = (a.x - c.x) * (b.y - c.y);
  GDMR_PRECISE double r = (a.y - c.y) * (b.x - c.x);
  GDMR_PRECISE double det = l - r;
  GDMR_PRECISE double bound = GDMR_K_ORIENT_BOUND * (GDMR_ABS(l) + GDMR_ABS(r));
  return det > bound ? 1 : (-det > bound ? -1 : 0);
}

/* The in-circle filter, as orient2d_filter: for a, b, c counter-clockwise, +1 / -1 when the bound certifies that d
 * lies inside / outside their circumcircle, 0 when it cannot. */
GDMR_FN int incircle_filter(GDMR_REAL2 a, GDMR_REAL2 b, GDMR_REAL2 c, GDMR_REAL2 d) {
  GDMR_PRECISE double adx = a.x - d.x, ady = a.y - d.y;
  GDMR_PRECISE double bdx = b.x - d.x, bdy = b.y - d.y;
  GDMR_PRECISE double cdx = c.x - d.x, cdy = c.y - d.y;
  GDMR_PRECISE double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  GDMR_PRECISE double cdxady = cdx * ady, adxcdy = adx * cdy;
  GDMR_PRECISE double adxbdy = adx * bdy, bdxady = bdx * ady;
  GDMR_PRECISE double alift = adx * adx + ady * ady;
  GDMR_PRECISE double blift = bdx * bdx + bdy * bdy;
  GDMR_PRECISE double clift = cdx * cdx + cdy * cdy;
  GDMR_PRECISE double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  GDMR_PRECISE double permanent = (GDMR_ABS(bdxcdy) + GDMR_ABS(cdxbdy)) * alift +
                                  (GDMR_ABS(cdxady) + GDMR_ABS(adxcdy)) * blift +
                                  (GDMR_ABS(adxbdy) + GDMR_ABS(bdxady)) * clift;
  GDMR_PRECISE double bound = GDMR_K_INCIRCLE_BOUND * permanent;
  return det > bound ? 1 : (-det > bound ? -1 : 0);
}

GDMR_FN double dist2(GDMR_REAL2 a, GDMR_REAL2 b) {
  GDMR_PRECISE double dx = a.x - b.x, dy = a.y - b.y;
  GDMR_PRECISE double r = dx * dx + dy * dy;
  return r;
}

GDMR_FN Shape tri_shape(GDMR_REAL2 a, GDMR_REAL2 b, GDMR_REAL2 c) {
  Shape s;
  s.l0 = dist2(a, b);
  s.l1 = dist2(b, c);
  s.l2 = dist2(c, a);
  GDMR_PRECISE double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  GDMR_PRECISE double area = 0.5 * (bx * cy - by * cx);
  s.area = area;
  return s;
}

GDMR_FN double shortest2(Shape s) { return GDMR_MIN(s.l0, GDMR_MIN(s.l1, s.l2)); }

/* (R / shortest edge)^2 = l0 l1 l2 / (16 A^2 s), which is 1 / (4 sin^2 theta_min); formed from three
 * dimensionless factors so it neither overflows nor underflows far from unit scale. */
GDMR_FN double radius_edge2(Shape s) {
  GDMR_PRECISE double a4 = 4.0 * s.area;
  GDMR_PRECISE double r = (s.l0 / a4) * (s.l1 / a4) * (s.l2 / shortest2(s));
  return r;
}

/* Shape quality in [0, 1]: 4 sqrt(3) A / (l0 + l1 + l2); 1 for an equilateral triangle, 0 for a degenerate one. */
GDMR_FN double quality(Shape s) {
  GDMR_PRECISE double r = GDMR_K_QUALITY * s.area / (s.l0 + s.l1 + s.l2);
  return r;
}

/* Circumcentre, computed relative to a for accuracy. */
GDMR_FN GDMR_REAL2 circumcenter(GDMR_REAL2 a, GDMR_REAL2 b, GDMR_REAL2 c) {
  GDMR_PRECISE double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  GDMR_PRECISE double bl = bx * bx + by * by, cl = cx * cx + cy * cy;
  GDMR_PRECISE double d = 0.5 / (bx * cy - by * cx);
  GDMR_PRECISE double rx = a.x + (cy * bl - by * cl) * d, ry = a.y + (bx * cl - cx * bl) * d;
  return GDMR_MAKE2(rx, ry);
}

/* The Steiner point of a poor counter-clockwise triangle (a, b, c): Üngör's off-centre, as Triangle 1.6 places it
 * by default. On the perpendicular bisector of the shortest edge pq, on the triangle's side, lies the point o at
 * distance off |pq| from the edge's midpoint; where o is nearer to p than the circumcentre is, o is inserted
 * instead. With off = 0.475 cot(theta / 2) (rules_params: a little inside the point whose triangle with pq has
 * exactly the angle bound theta), the triangle o makes with the shortest edge is good at once, so refinement
 * grades from small features outwards instead of filling the domain with circumcentres: meshes several times
 * smaller at 30-34 degrees, and termination at bounds where circumcentres run forever. off <= 0: the plain
 * circumcentre (the paper's rule, --circumcentres). Ties between equal edges are broken as Triangle does
 * (ab only when strictly shortest, then ca before bc). */
GDMR_FN GDMR_REAL2 steiner_point(GDMR_REAL2 a, GDMR_REAL2 b, GDMR_REAL2 c, double off) {
  GDMR_REAL2 cc = circumcenter(a, b, c);
  if (!(off > 0.0)) return cc;
  GDMR_PRECISE double ab = dist2(a, b), ca = dist2(c, a), bc = dist2(b, c);
  /* p: the shortest edge's start; (ex, ey): the edge vector; sgn: +1 when the triangle lies left of p -> p + e. */
  GDMR_REAL2 p = a;
  GDMR_PRECISE double ex = b.x - a.x, ey = b.y - a.y;
  double sgn = 1.0;
  if (!(ab < ca && ab < bc)) {
    if (ca < bc) {
      ex = c.x - a.x;
      ey = c.y - a.y;
      sgn = -1.0;
    } else {
      p = b;
      ex = c.x - b.x;
      ey = c.y - b.y;
    }
  }
  GDMR_PRECISE double ox = 0.5 * ex - sgn * off * ey, oy = 0.5 * ey + sgn * off * ex;
  GDMR_PRECISE double cx = cc.x - p.x, cy = cc.y - p.y;
  GDMR_PRECISE double od = ox * ox + oy * oy, cd = cx * cx + cy * cy;
  if (!(od < cd)) return cc;
  GDMR_PRECISE double rx = p.x + ox, ry = p.y + oy;
  return GDMR_MAKE2(rx, ry);
}

/* Star search, beyond Triangle's range (angle bounds above GDMR_STAR_SEARCH_ABOVE_DEG, where Triangle's off-centres
 * stop terminating): when the off-centre of a poor triangle would leave a poor triangle in its star (the new
 * triangles joining the point to its cavity's boundary) or an edge shorter than the triangle's shortest edge pq,
 * the point is chosen among GDMR_STAR_CANDIDATES points instead: GDMR_STAR_HEIGHTS heights on pq's bisector, from
 * the off-centre's down to 7/8 |pq| (where, on the bisector, the new edges to p and q are still |pq| long), each
 * with GDMR_STAR_SHIFTS shifts of |pq| / 8 either side along pq. Each candidate's star is scored (star_edge): the
 * number of poor star triangles, its scale (the shortest new edge and the shortest edge of every poor star
 * triangle, relative to |pq| and capped at 1) and its worst radius-edge ratio; the fewest poor star triangles win,
 * then the largest scale, then the smallest worst ratio (star_better). An off-centre fixes its own triangle but
 * leaves poor ones in its star, whose points do the same a little smaller: that cascade is what makes refinement
 * run forever at 35-37 degrees, and choosing the point that leaves the fewest, without shrinking the scale, ends
 * it. A search in the spirit of Erten and Üngör's locally optimal Steiner points (a sampled selection region
 * instead of their closed-form one). */
#define GDMR_STAR_SEARCH_ABOVE_DEG 34.0
#define GDMR_STAR_HEIGHTS 6
#define GDMR_STAR_SHIFTS 2
#define GDMR_STAR_CANDIDATES (GDMR_STAR_HEIGHTS * (2 * GDMR_STAR_SHIFTS + 1))
/* A candidate whose cavity would hold more triangles than this is not taken (its star is not scored). Small, so the
 * search's cavity fits the GPU passes' private memory beside the main cavity: lavapipe (Mesa 22.3) went wrong with
 * a second GDMR_MAX_FOOTPRINT-sized array (walks of one point giving different answers before and after it). */
#define GDMR_STAR_MAX_CAVITY 16u

struct StarScore {
  double worst;  /* largest squared radius-edge ratio of a star triangle */
  double scale2; /* smallest squared new edge, or shortest edge of a poor star triangle */
  int poor;      /* poor star triangles */
  int ok;        /* 1: every star triangle counter-clockwise (and, by the caller, the point placeable) */
};

GDMR_FN StarScore star_begin() {
  StarScore s;
  s.worst = 0.0;
  s.scale2 = GDMR_K_HUGE;
  s.poor = 0;
  s.ok = 1;
  return s;
}

/* Adds the star triangle (u, v, x) of boundary edge u -> v (counter-clockwise around the cavity). */
GDMR_FN StarScore star_edge(StarScore s, GDMR_REAL2 u, GDMR_REAL2 v, GDMR_REAL2 x, double ratio_bound2) {
  Shape sh = tri_shape(u, v, x);
  if (!(sh.area > 0.0)) {
    s.ok = 0;
    return s;
  }
  double re2 = radius_edge2(sh);
  double e2 = GDMR_MIN(sh.l1, sh.l2); /* the new edges v -> x and x -> u */
  if (re2 > ratio_bound2) {
    e2 = GDMR_MIN(e2, shortest2(sh));
    s.poor = s.poor + 1;
  }
  s.scale2 = GDMR_MIN(s.scale2, e2);
  s.worst = GDMR_MAX(s.worst, re2);
  return s;
}

/* The score's scale relative to the poor triangle's shortest edge (squared, capped at 1). */
GDMR_FN double star_scale(StarScore s, double short2) {
  GDMR_PRECISE double r = s.scale2 / short2;
  return GDMR_MIN(r, GDMR_K_ONE);
}

/* Is candidate score c better than the best so far, b (both placeable)? Fewer poor star triangles (each is
 * refined again later), then the larger scale, then the smaller worst ratio. */
GDMR_FN bool star_better(StarScore c, StarScore b, double short2) {
  double sc = star_scale(c, short2), sb = star_scale(b, short2);
  if (c.poor != b.poor) return c.poor < b.poor;
  if (sc != sb) return sc > sb;
  return c.worst < b.worst;
}

/* Does the off-centre need no search: its star is all good and keeps the scale? */
GDMR_FN bool star_good(StarScore s, double ratio_bound2, double short2) {
  return s.ok != 0 && s.worst <= ratio_bound2 && star_scale(s, short2) >= GDMR_K_ONE;
}

/* Candidate k (1 <= k < GDMR_STAR_CANDIDATES; k = GDMR_STAR_SHIFTS is the off-centre itself, skipped by the
 * callers) for the poor counter-clockwise triangle (a, b, c) whose off-centre (steiner_point) is `base`. */
GDMR_FN GDMR_REAL2 star_candidate(GDMR_REAL2 a, GDMR_REAL2 b, GDMR_REAL2 c, GDMR_REAL2 base, int k) {
  GDMR_PRECISE double ab = dist2(a, b), ca = dist2(c, a), bc = dist2(b, c);
  GDMR_REAL2 p = a, q = b; /* the shortest edge, with steiner_point's tie rule, counter-clockwise */
  if (!(ab < ca && ab < bc)) {
    if (ca < bc) {
      p = c;
      q = a;
    } else {
      p = b;
      q = c;
    }
  }
  GDMR_PRECISE double len = GDMR_SQRT(dist2(p, q));
  GDMR_PRECISE double mx = (p.x + q.x) * 0.5, my = (p.y + q.y) * 0.5;
  GDMR_PRECISE double ux = (q.x - p.x) / len, uy = (q.y - p.y) / len; /* along pq; the normal (-uy, ux) */
  GDMR_PRECISE double h0 = (base.x - mx) * (-uy) + (base.y - my) * ux;
  GDMR_PRECISE double hmin = 0.875 * len;
  int i = k / (2 * GDMR_STAR_SHIFTS + 1), j = k - i * (2 * GDMR_STAR_SHIFTS + 1) - GDMR_STAR_SHIFTS;
  GDMR_PRECISE double h = h0 - (h0 - hmin) * double(i) / double(GDMR_STAR_HEIGHTS - 1);
  GDMR_PRECISE double sft = 0.125 * len * double(j);
  GDMR_PRECISE double rx = mx - uy * h + ux * sft, ry = my + ux * h + uy * sft;
  return GDMR_MAKE2(rx, ry);
}

/* The order in which poor triangles' points are taken (larger first; the MIS breaks ties by source id).
 * Worst first (the paper's order, and whenever an area bound is in force): the larger of the triangle's excess
 * over the radius-edge bound and over its area bound. Graded (pure angle bounds): the shortest edge first, the
 * order of Triangle's queue of bad triangles. Refining small features before the triangles around them lets the
 * mesh grade outwards from them; worst first refines coarse skinny triangles that the small features' refinement
 * later splits again, which made meshes 1.2 to 4.6 times Triangle's at 30 to 34 degrees. */
GDMR_FN double triangle_priority(bool graded, bool bad_angle, bool bad_area, double re2, double ratio_bound2, Shape s,
                                 double amax) {
  GDMR_PRECISE double p = 0.0;
  if (graded) {
    p = 1.0 / shortest2(s);
    return p;
  }
  if (bad_angle) p = re2 / ratio_bound2;
  if (bad_area) {
    GDMR_PRECISE double q = s.area / amax;
    p = GDMR_MAX(p, q);
  }
  return p;
}

/* Does p encroach upon subsegment (a, b)? Inside its diametral circle (the angle apb is obtuse) and, with lens > 0,
 * inside its diametral lens too: the angle apb is at least 180 - 2 theta degrees, where lens = cos^2(2 theta)
 * (Shewchuk's lenses, Triangle's test for quality meshing, which keeps the angle guarantee and splits fewer
 * subsegments). lens = 0: the diametral circle (conforming Delaunay, -D). */
GDMR_FN bool encroaches(GDMR_REAL2 a, GDMR_REAL2 b, GDMR_REAL2 p, double lens) {
  GDMR_PRECISE double ux = a.x - p.x, uy = a.y - p.y, vx = b.x - p.x, vy = b.y - p.y;
  GDMR_PRECISE double dot = ux * vx + uy * vy;
  if (!(dot < 0.0)) return false;
  GDMR_PRECISE double lhs = dot * dot, rhs = lens * (ux * ux + uy * uy) * (vx * vx + vy * vy);
  return lhs >= rhs;
}

/* 2^round(log2 x) from the binary exponent (no transcendentals: GLSL has none for doubles): x = m 2^e with m in
 * [0.5, 1), and round(log2 x) is e when m >= 2^-1/2. */
GDMR_FN double pow2_nearest(double x) {
  int e = 0;
  double m = GDMR_FREXP(x, e);
  return GDMR_LDEXP(GDMR_K_ONE, m >= GDMR_K_SQRT_HALF ? e : e - 1);
}

/* Where a subsegment from its acute end `from` to `to` is split with concentric shells (Ruppert's, Triangle's):
 * at the power of two nearest half its length from `from` (so in [0.354, 0.707] of it), so that the splits of all
 * the subsegments around a small input angle land on shared circles and leave no ever shorter edges between them. */
GDMR_FN GDMR_REAL2 shell_split_point(GDMR_REAL2 from, GDMR_REAL2 to) {
  GDMR_PRECISE double len = GDMR_SQRT(dist2(from, to));
  GDMR_PRECISE double f = pow2_nearest(0.5 * len) / len;
  GDMR_PRECISE double rx = from.x + (to.x - from.x) * f, ry = from.y + (to.y - from.y) * f;
  return GDMR_MAKE2(rx, ry);
}

/* The split point of a subsegment without an acute end. */
GDMR_FN GDMR_REAL2 midpoint(GDMR_REAL2 a, GDMR_REAL2 b) {
  GDMR_PRECISE double rx = (a.x + b.x) * 0.5, ry = (a.y + b.y) * 0.5;
  return GDMR_MAKE2(rx, ry);
}

/* Are vertices p and q on one concentric shell around input vertex v (equidistant from it up to rounding, as
 * shell splits leave them)? Only such a pair next to a small input angle makes a triangle that no refinement can
 * fix (the small-angle exemption, docs/CLI.md). */
GDMR_FN bool on_one_shell(GDMR_REAL2 p, GDMR_REAL2 q, GDMR_REAL2 v) {
  GDMR_PRECISE double d1 = GDMR_SQRT(dist2(p, v)), d2 = GDMR_SQRT(dist2(q, v));
  GDMR_PRECISE double diff = GDMR_ABS(d1 - d2);
  GDMR_PRECISE double tol = GDMR_K_SHELL_TOLERANCE * GDMR_MAX(d1, d2);
  return diff <= tol;
}

/* Is a poor triangle too small for its coordinates to be improved? Its shortest edge is below 2^-44 of the largest
 * coordinate magnitude of its vertices (about 256 units in the last place): a Steiner point there rounds by a
 * sizeable part of the edge, and refinement could pile up rounded points without ever making a good triangle.
 * Such a triangle gets no candidate (it stays poor and is reported). Scale-free: the driver's scaled frame keeps
 * it meaningful. */
GDMR_FN bool below_resolution(GDMR_REAL2 a, GDMR_REAL2 b, GDMR_REAL2 c, Shape s) {
  double mag = GDMR_MAX(GDMR_MAX(GDMR_MAX(GDMR_ABS(a.x), GDMR_ABS(a.y)), GDMR_MAX(GDMR_ABS(b.x), GDMR_ABS(b.y))),
                        GDMR_MAX(GDMR_ABS(c.x), GDMR_ABS(c.y)));
  GDMR_PRECISE double limit = mag * GDMR_K_RESOLUTION;
  GDMR_PRECISE double limit2 = limit * limit;
  return shortest2(s) < limit2;
}

#ifdef __cplusplus
}  // namespace gdmr
#endif

#endif /* GDMR_RULES_MATH_H */
