// Robust geometric predicates. Every topological decision (which side, inside a circle) goes through these.
// A floating-point evaluation with a forward error bound answers the easy cases inline; when the bound cannot
// certify the sign, the exact evaluation (CGAL's exact predicates) decides. The GPU shaders use the same filter
// and bounds (shaders/predicates.glsl), so host and device agree on every certified answer.
#pragma once
#include <cmath>

#include "pslg.h"

namespace gdmr {

// Error-bound constants for the double filters (Shewchuk, "Adaptive Precision Floating-Point Arithmetic and
// Fast Robust Geometric Predicates", 1997: ccwerrboundA and iccerrboundA with epsilon = 2^-53).
inline constexpr double kEps = 1.1102230246251565e-16;
inline constexpr double kOrientBound = (3.0 + 16.0 * kEps) * kEps;
inline constexpr double kIncircleBound = (10.0 + 96.0 * kEps) * kEps;

int orient2d_exact(Vec2 a, Vec2 b, Vec2 c);
int incircle_exact(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// The double filter alone: +1 / -1 when the error bound certifies the sign of orient2d, 0 when it cannot (the
// exact evaluation must decide). Exposed so tests can tell which cases reach the exact stage.
inline int orient2d_filter(Vec2 a, Vec2 b, Vec2 c) {
  const double l = (a.x - c.x) * (b.y - c.y);
  const double r = (a.y - c.y) * (b.x - c.x);
  const double det = l - r;
  const double bound = kOrientBound * (std::fabs(l) + std::fabs(r));
  return det > bound ? 1 : -det > bound ? -1 : 0;
}

// +1 if a, b, c turn counter-clockwise, -1 clockwise, 0 collinear.
inline int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  const int s = orient2d_filter(a, b, c);
  return s != 0 ? s : orient2d_exact(a, b, c);
}

// The incircle filter alone, as orient2d_filter: 0 when the bound cannot certify the sign.
inline int incircle_filter(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double adx = a.x - d.x, ady = a.y - d.y;
  const double bdx = b.x - d.x, bdy = b.y - d.y;
  const double cdx = c.x - d.x, cdy = c.y - d.y;
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double alift = adx * adx + ady * ady;
  const double blift = bdx * bdx + bdy * bdy;
  const double clift = cdx * cdx + cdy * cdy;
  const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * alift +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * blift +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * clift;
  const double bound = kIncircleBound * permanent;
  return det > bound ? 1 : -det > bound ? -1 : 0;
}

// For a, b, c counter-clockwise: +1 if d lies strictly inside their circumcircle, -1 outside, 0 on it.
inline int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int s = incircle_filter(a, b, c, d);
  return s != 0 ? s : incircle_exact(a, b, c, d);
}

}  // namespace gdmr
