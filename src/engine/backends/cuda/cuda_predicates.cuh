// Robust orient2d / incircle on the device, with the host's answers (core/predicates.h) on every input.
//
// Stage 1 is the host's filter, the same text (core/rules_math.h): the same double expressions in the same order
// and the same error-bound constants (Shewchuk 1997, ccwerrboundA / iccerrboundA with epsilon = 2^-53). The bounds hold
// only for the plain rounded evaluation, so these kernels are compiled with --fmad=false (CMakeLists.txt): with
// contraction on, nvcc would fuse a*b - c*d into fma(a, b, -c*d), whose error is not what the bound covers, and
// whose result differs in the last bit from the host's, so host and device could certify different signs. The
// same flag keeps the constructions (circumcentres, split points) bit-identical to the host's.
//
// Stage 2, only when the bound cannot certify the sign, evaluates the determinant exactly with floating-point
// expansions (Shewchuk 1997, after Dekker and Priest): a value is a sum of doubles kept nonoverlapping and in
// increasing magnitude, so its sign is the sign of its last (largest) component. two_sum is Knuth's exact sum;
// two_product takes the exact rounding error of a product from one fused multiply-add, which CUDA's fma() always
// is (explicit fma calls are unaffected by --fmad=false). Exact for inputs whose products neither overflow nor
// fall below the normal range (|coordinates| within about 2^-200 .. 2^200, as the GLSL stage documents).
//   orient2d: (ax-cx)(by-cy) - (ay-cy)(bx-cx) expanded into six products of input coordinates.
//   incircle: the differences to d are exact two-component values (hi + lo); for each cyclic (u, v, w) of
//     (a, b, c) the term lift(u) * cross(v, w) is built from compressed degree-2 expansions and added, product by
//     product, into the accumulator, which is compressed after each lift component.
// Capacity: Compress leaves components at least 52 binary orders apart, so a compressed expansion of doubles has
// at most about 42 components whatever the data; every expansion compresses itself when full before growing, so
// no array is ever overrun and no component is ever dropped within that range.
#pragma once

#include "core/rules_math.h"  // stage 1: orient2d_filter, incircle_filter (the host's and the shaders' text)

namespace gdmr::cuda {

// x + y == a + b exactly, x = fl(a + b) (no precondition on the magnitudes).
__device__ __forceinline__ void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

// x + y == a * b exactly, x = fl(a * b).
__device__ __forceinline__ void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = fma(a, b, -x);
}

// A nonoverlapping expansion of at most Cap components, increasing magnitude, zero components eliminated.
template <int Cap>
struct Expansion {
  double c[Cap];
  int n = 0;

  // Shewchuk's Compress, in place (TwoSum where he has FastTwoSum: the same results, valid without ordering).
  __device__ void compress() {
    if (n <= 1) return;
    int bottom = n - 1;
    double q = c[bottom];
    for (int i = n - 2; i >= 0; --i) {  // top down: writes land at bottom > i, already read
      double s, e;
      two_sum(q, c[i], s, e);
      if (e != 0.0) {
        c[bottom--] = s;
        q = e;
      } else {
        q = s;
      }
    }
    c[bottom] = q;
    int top = 0;
    for (int i = bottom + 1; i < n; ++i) {  // bottom up: writes land at top < i
      double s, e;
      two_sum(c[i], q, s, e);
      if (e != 0.0) c[top++] = e;
      q = s;
    }
    c[top] = q;
    n = top + 1;
  }

  // Adds b exactly (Shewchuk's Grow-Expansion with zero elimination). Grows by at most one component.
  __device__ void add(double b) {
    if (n == Cap) compress();
    double q = b;
    int h = 0;
    for (int i = 0; i < n; ++i) {  // h <= i: in place is safe
      double s, e;
      two_sum(q, c[i], s, e);
      q = s;
      if (e != 0.0) c[h++] = e;
    }
    if ((q != 0.0 || h == 0) && h < Cap) c[h++] = q;  // h < Cap always holds after the compress (see above)
    n = h;
  }

  __device__ void add_product(double a, double b) {
    if (a == 0.0 || b == 0.0) return;
    double x, y;
    two_product(a, b, x, y);
    add(y);
    add(x);
  }

  __device__ int sign() const {
    if (n == 0) return 0;
    const double top = c[n - 1];
    return top > 0.0 ? 1 : top < 0.0 ? -1 : 0;
  }
};

__device__ __noinline__ inline int orient2d_exact(double2 a, double2 b, double2 c) {
  Expansion<16> e;  // 12 components at most
  e.add_product(a.x, b.y);
  e.add_product(-a.x, c.y);
  e.add_product(-c.x, b.y);
  e.add_product(-a.y, b.x);
  e.add_product(a.y, c.x);
  e.add_product(b.x, c.y);
  return e.sign();
}

__device__ __noinline__ inline int incircle_exact(double2 a, double2 b, double2 c, double2 d) {
  double hx[3], lx[3], hy[3], ly[3];
  const double2 p[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    two_sum(p[i].x, -d.x, hx[i], lx[i]);
    two_sum(p[i].y, -d.y, hy[i], ly[i]);
  }
  Expansion<64> acc;
  for (int u = 0; u < 3; ++u) {
    const int v = (u + 1) % 3, w = (u + 2) % 3;
    // cross(v, w) = vx wy - wx vy, each coordinate hi + lo: 8 products.
    Expansion<32> cross;
    const double vx[2] = {hx[v], lx[v]}, vy[2] = {hy[v], ly[v]}, wx[2] = {hx[w], lx[w]}, wy[2] = {hy[w], ly[w]};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        cross.add_product(vx[i], wy[j]);
        cross.add_product(-wx[i], vy[j]);
      }
    cross.compress();
    if (cross.sign() == 0) continue;  // the term vanishes
    // lift(u) = ux^2 + uy^2 with (h + l)^2 = h h + (2h) l + l l (doubling is exact): 6 products.
    Expansion<32> lift;
    lift.add_product(hx[u], hx[u]);
    lift.add_product(2.0 * hx[u], lx[u]);
    lift.add_product(lx[u], lx[u]);
    lift.add_product(hy[u], hy[u]);
    lift.add_product(2.0 * hy[u], ly[u]);
    lift.add_product(ly[u], ly[u]);
    lift.compress();
    for (int i = 0; i < lift.n; ++i) {
      for (int j = 0; j < cross.n; ++j) acc.add_product(lift.c[i], cross.c[j]);
      acc.compress();
    }
  }
  return acc.sign();
}

// +1 if a, b, c turn counter-clockwise, -1 clockwise, 0 collinear. Stage 1 is rules_math.h's filter (the host's
// and the shaders' text).
__device__ inline int orient2d(double2 a, double2 b, double2 c) {
  const int s = ::gdmr::orient2d_filter(a, b, c);
  return s != 0 ? s : orient2d_exact(a, b, c);
}

// For a, b, c counter-clockwise: +1 if d lies strictly inside their circumcircle, -1 outside, 0 on it.
__device__ inline int incircle(double2 a, double2 b, double2 c, double2 d) {
  const int s = ::gdmr::incircle_filter(a, b, c, d);
  return s != 0 ? s : incircle_exact(a, b, c, d);
}

}  // namespace gdmr::cuda
