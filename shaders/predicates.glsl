/* gdmr robust geometric predicates on the GPU (GLSL, doubles).
 *
 *   int orient2d(dvec2 a, dvec2 b, dvec2 c)            +1 a,b,c counter-clockwise, -1 clockwise, 0 collinear
 *   int incircle(dvec2 a, dvec2 b, dvec2 c, dvec2 d)   for a,b,c counter-clockwise: +1 d strictly inside their
 *                                                      circumcircle, -1 outside, 0 on it (the sign of the usual
 *                                                      4x4 lifted determinant, so it flips for clockwise a,b,c)
 *   orient2d_ex / incircle_ex(..., inout uint info)    the same, and OR into `info`: GDMR_PRED_FILTER_FAILED when
 *                                                      the exact path decided, GDMR_PRED_CAPACITY if an expansion
 *                                                      outgrew its array (outside the range below: the sign may
 *                                                      then be wrong), and in bits 8..15 the longest expansion
 *                                                      held (the max with what was there).
 *
 * Stage 1 is the host's filter, the same text (src/engine/core/rules_math.h, orient2d_filter / incircle_filter): the same double
 * expression and the same error-bound constants (Shewchuk 1997, ccwerrboundA / iccerrboundA), so host and device
 * certify exactly the same cases with the same answers. Every intermediate is `precise`: the compiler may then
 * neither contract a*b+c into an fma nor reassociate, which both the bounds and the exact stage rely on.
 *
 * Stage 2, when the bound cannot certify the sign, evaluates the determinant exactly with floating-point
 * expansions (Shewchuk 1997, after Dekker 1971 and Priest 1991): a value is a sum of doubles kept nonoverlapping
 * and in increasing magnitude; two_sum and two_product (Dekker's splitting; GLSL's double fma is not reliably a
 * true fused operation) produce exact errors, grow-expansion adds one double exactly, compress shortens an
 * expansion. The sign of a nonoverlapping expansion is the sign of its largest component.
 *   orient2d: the six coordinate products, at most 12 components, always fits.
 *   incircle: differences to d are two-component expansions (hi + lo, exact); each of the three terms
 *     lift(u) * cross(v, w) is formed from compressed degree-2 expansions, and the accumulator is compressed
 *     after every pass over the cross product.
 *
 * Exact range. Let every input coordinate be 0 or 2^-L <= |x| < 2^H. The sign is exact when
 *   L <= 200 and H <= 200   (nothing overflows, Dekker splitting included, and every product of the exact stage
 *                            is a multiple of 2^(-4L-208) >= 2^-1008: no underflow, so subnormals never occur)
 *   L + H <= 128            (the fixed arrays suffice: coordinates of one call within a magnitude ratio of 2^128,
 *                            e.g. 1e-19 .. 1e19 or 1e-32 .. 1e6)
 * Why the arrays suffice: in compress's first pass (top down), a component is emitted only when adding the next
 * smaller input lost bits below its ulp, and everything still to come is smaller than that ulp, so the emitted
 * g1 > g2 > ... satisfy |g(k+1)| <= ulp(g(k)): 52 binary orders of magnitude apart. All components are nonzero
 * multiples of the quantum (the smallest ulp of the inputs, to the power of the degree), and the second pass only
 * merges, so a compressed expansion of magnitude below 2^E has at most 2 + (E + 1 - log2 quantum) / 52
 * components. Degree-2 values (< 2^(2H+3), quantum 2^(-2L-104)) then have at most 9, the degree-4 accumulator
 * (< 2^(4H+10), quantum 2^(-4L-208)) at most 16, plus at most 18 added per pass: 34 of its 36 slots. orient2d
 * needs only L <= 450 and H <= 450. Outside the range GDMR_PRED_CAPACITY reports an overflow.
 *
 * Needs `#version 450` (double is core) and nothing else. Uses a module-scope scratch array (gdmr_xp); shaders
 * that never reach the exact stage pay nothing but its declaration.
 */
#ifndef GDMR_PREDICATES_GLSL
#define GDMR_PREDICATES_GLSL

#include "rules_math.h" /* stage 1, the double filters (orient2d_filter, incircle_filter), and their bounds */

const double GDMR_SPLITTER = 134217729.0LF; /* 2^27 + 1: splits a 53-bit significand into two 26-bit halves */

#define GDMR_PRED_FILTER_FAILED 1u
#define GDMR_PRED_CAPACITY 2u
#define GDMR_PRED_LEN_SHIFT 8u

/* Scratch for the exact stage: [0,16) a cross product, [16,32) a lift, [32,68) the accumulator. */
#define GDMR_XP_CROSS 0
#define GDMR_XP_LIFT 16
#define GDMR_XP_ACC 32
#define GDMR_XP_SMALL_CAP 16
#define GDMR_XP_ACC_CAP 36
double gdmr_xp[68];

/* x + y == a + b exactly, x = fl(a + b) (Knuth's TwoSum: no precondition on the magnitudes). */
void gdmr_two_sum(double a, double b, out double x, out double y) {
  precise double s = a + b;
  precise double bv = s - a;
  precise double av = s - bv;
  precise double br = b - bv;
  precise double ar = a - av;
  precise double e = ar + br;
  x = s;
  y = e;
}

/* a == hi + lo, each with at most 26 significant bits (Dekker). */
void gdmr_split(double a, out double hi, out double lo) {
  precise double c = GDMR_SPLITTER * a;
  precise double big = c - a;
  precise double h = c - big;
  precise double l = a - h;
  hi = h;
  lo = l;
}

/* x + y == a * b exactly, x = fl(a * b) (Dekker's product). */
void gdmr_two_product(double a, double b, out double x, out double y) {
  double ah, al, bh, bl;
  gdmr_split(a, ah, al);
  gdmr_split(b, bh, bl);
  precise double p = a * b;
  precise double e1 = p - ah * bh;
  precise double e2 = e1 - al * bh;
  precise double e3 = e2 - ah * bl;
  precise double e = al * bl - e3;
  x = p;
  y = e;
}

void gdmr_note_len(inout uint info, int n) {
  const uint seen = (info >> GDMR_PRED_LEN_SHIFT) & 0xFFu;
  if (uint(n) > seen) info = (info & ~(0xFFu << GDMR_PRED_LEN_SHIFT)) | (uint(min(n, 255)) << GDMR_PRED_LEN_SHIFT);
}

/* Adds b to the nonoverlapping expansion gdmr_xp[base, base+n) in place, dropping zero components
 * (Shewchuk's Grow-Expansion with zero elimination). The write index never passes the read index, so in place is
 * safe; the expansion grows by at most one component. */
void gdmr_grow(int base, inout int n, int cap, double b, inout uint info) {
  double q = b;
  int h = 0;
  for (int i = 0; i < n; ++i) {
    double qn, err;
    gdmr_two_sum(q, gdmr_xp[base + i], qn, err);
    q = qn;
    if (err != 0.0LF) {
      gdmr_xp[base + h] = err;
      ++h;
    }
  }
  if (q != 0.0LF || h == 0) {
    if (h < cap) {
      gdmr_xp[base + h] = q;
      ++h;
    } else {
      info |= GDMR_PRED_CAPACITY;
    }
  }
  n = h;
}

/* Adds the exact product a * b. (One grow call site, looped: the exact stage is kept to a few inlined call sites
 * so the driver's compiler has little code to chew on; lavapipe needs tens of seconds for a fully inlined one.) */
void gdmr_add_product(int base, inout int n, int cap, double a, double b, inout uint info) {
  if (a == 0.0LF || b == 0.0LF) return;
  double x, y;
  gdmr_two_product(a, b, x, y);
  for (int k = 0; k < 2; ++k) gdmr_grow(base, n, cap, k == 0 ? y : x, info);
  gdmr_note_len(info, n);
}

/* Shewchuk's Compress, in place: same value, nonoverlapping, increasing, no zero components unless the value is 0.
 * (TwoSum where Shewchuk has FastTwoSum: identical results wherever FastTwoSum is valid, and valid everywhere.) */
void gdmr_compress(int base, inout int n) {
  if (n <= 1) return;
  int bottom = n - 1;
  double q = gdmr_xp[base + bottom];
  for (int i = n - 2; i >= 0; --i) {
    double qn, err;
    gdmr_two_sum(q, gdmr_xp[base + i], qn, err);
    if (err != 0.0LF) {
      gdmr_xp[base + bottom] = qn;
      --bottom;
      q = err;
    } else {
      q = qn;
    }
  }
  gdmr_xp[base + bottom] = q;
  int top = 0;
  for (int i = bottom + 1; i < n; ++i) {
    double qn, err;
    gdmr_two_sum(gdmr_xp[base + i], q, qn, err);
    if (err != 0.0LF) {
      gdmr_xp[base + top] = err;
      ++top;
    }
    q = qn;
  }
  gdmr_xp[base + top] = q;
  n = top + 1;
}

int gdmr_expansion_sign(int base, int n) {
  return n == 0 ? 0 : int(sign(gdmr_xp[base + n - 1]));
}

/* (ax-cx)(by-cy) - (ay-cy)(bx-cx) expanded into six products of input coordinates, summed exactly. */
int gdmr_orient2d_exact(dvec2 a, dvec2 b, dvec2 c, inout uint info) {
  const double f[6] = double[6](a.x, -a.x, -c.x, -a.y, a.y, b.x);
  const double g[6] = double[6](b.y, c.y, b.y, b.x, c.x, c.y);
  int n = 0;
  for (int k = 0; k < 6; ++k) gdmr_add_product(GDMR_XP_ACC, n, GDMR_XP_ACC_CAP, f[k], g[k], info);
  return gdmr_expansion_sign(GDMR_XP_ACC, n);
}

/* The sum over the three cyclic (u, v, w) of (a, b, c) of lift(u) * cross(v, w), where
 * lift(u) = ux^2 + uy^2 and cross(v, w) = vx wy - wx vy, and every coordinate is the exact difference to d as
 * hi + lo. Per term, phase 0 forms cross (8 products, compressed), phase 1 lift (6 products: (h + l)^2 =
 * h h + (2h) l + l l, doubling being exact; compressed), phase 2 adds lift * cross to the accumulator, one lift
 * component at a time, compressing after each. Written as one loop nest so that add_product and compress are
 * inlined once each. */
int gdmr_incircle_exact(dvec2 a, dvec2 b, dvec2 c, dvec2 d, inout uint info) {
  double hx[3], lx[3], hy[3], ly[3];
  const dvec2 p[3] = dvec2[3](a, b, c);
  for (int i = 0; i < 3; ++i) {
    gdmr_two_sum(p[i].x, -d.x, hx[i], lx[i]);
    gdmr_two_sum(p[i].y, -d.y, hy[i], ly[i]);
  }
  int nc = 0, nl = 0, nacc = 0;
  for (int u = 0; u < 3; ++u) {
    const int v = (u + 1) % 3, w = (u + 2) % 3;
    for (int phase = 0; phase < 3; ++phase) {
      const int base = phase == 0 ? GDMR_XP_CROSS : phase == 1 ? GDMR_XP_LIFT : GDMR_XP_ACC;
      const int cap = phase == 2 ? GDMR_XP_ACC_CAP : GDMR_XP_SMALL_CAP;
      const int m = phase == 0 ? 8 : phase == 1 ? 6 : nl * nc;
      const int block = phase == 2 ? nc : m;
      int len = phase == 2 ? nacc : 0;
      for (int k = 0; k < m; ++k) {
        double f, g;
        if (phase == 0) {
          /* vx wy (k = 0..3), then -wx vy (k = 4..7); hi/lo chosen by the bits of k */
          const int s = k < 4 ? v : w, t = k < 4 ? w : v;
          f = (k & 2) == 0 ? hx[s] : lx[s];
          g = (k & 1) == 0 ? hy[t] : ly[t];
          if (k >= 4) f = -f;
        } else if (phase == 1) {
          const int j = k % 3;
          const double h = k < 3 ? hx[u] : hy[u], l = k < 3 ? lx[u] : ly[u];
          f = j == 0 ? h : j == 1 ? 2.0LF * h : l;
          g = j == 0 ? h : l;
        } else {
          f = gdmr_xp[GDMR_XP_LIFT + k / nc];
          g = gdmr_xp[GDMR_XP_CROSS + k % nc];
        }
        gdmr_add_product(base, len, cap, f, g, info);
        if ((k + 1) % block == 0) gdmr_compress(base, len);
      }
      if (phase == 0) nc = len;
      if (phase == 1) nl = len;
      if (phase == 2) nacc = len;
      if (nc == 0) break; /* cross(v, w) == 0: the term vanishes */
    }
  }
  return gdmr_expansion_sign(GDMR_XP_ACC, nacc);
}

int orient2d_ex(dvec2 a, dvec2 b, dvec2 c, inout uint info) {
  int s = orient2d_filter(a, b, c); /* rules_math.h: the host's filter, operation for operation */
  if (s != 0) return s;
  info |= GDMR_PRED_FILTER_FAILED;
  return gdmr_orient2d_exact(a, b, c, info);
}

int incircle_ex(dvec2 a, dvec2 b, dvec2 c, dvec2 d, inout uint info) {
  int s = incircle_filter(a, b, c, d);
  if (s != 0) return s;
  info |= GDMR_PRED_FILTER_FAILED;
  return gdmr_incircle_exact(a, b, c, d, info);
}

int orient2d(dvec2 a, dvec2 b, dvec2 c) {
  uint info = 0u;
  return orient2d_ex(a, b, c, info);
}

int incircle(dvec2 a, dvec2 b, dvec2 c, dvec2 d) {
  uint info = 0u;
  return incircle_ex(a, b, c, d, info);
}

#endif /* GDMR_PREDICATES_GLSL */
