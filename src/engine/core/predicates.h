// Robust geometric predicates. Every topological decision (which side, inside a circle) goes through these.
// A floating-point evaluation with a forward error bound answers the easy cases inline; when the bound cannot
// certify the sign, the exact evaluation (CGAL's exact predicates) decides. The GPU shaders use the same filter
// and bounds (shaders/predicates.glsl), so host and device agree on every certified answer.
#pragma once
#include <cmath>

#include "pslg.h"
#include "rules_math.h"  // orient2d_filter, incircle_filter, GDMR_K_*_BOUND

namespace gdmr {

// Error-bound constants for the double filters (Shewchuk, "Adaptive Precision Floating-Point Arithmetic and
// Fast Robust Geometric Predicates", 1997: ccwerrboundA and iccerrboundA with epsilon = 2^-53).
inline constexpr double kEps = GDMR_K_EPS;
inline constexpr double kOrientBound = GDMR_K_ORIENT_BOUND;
inline constexpr double kIncircleBound = GDMR_K_INCIRCLE_BOUND;

int orient2d_exact(Vec2 a, Vec2 b, Vec2 c);
int incircle_exact(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// The double filters are rules_math.h's orient2d_filter and incircle_filter (one text for C++, GLSL and CUDA):
// +1 / -1 when the error bound certifies the sign, 0 when it cannot. Exposed so tests can tell which cases reach
// the exact stage.

// +1 if a, b, c turn counter-clockwise, -1 clockwise, 0 collinear.
inline int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  const int s = orient2d_filter(a, b, c);
  return s != 0 ? s : orient2d_exact(a, b, c);
}

// For a, b, c counter-clockwise: +1 if d lies strictly inside their circumcircle, -1 outside, 0 on it.
inline int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int s = incircle_filter(a, b, c, d);
  return s != 0 ? s : incircle_exact(a, b, c, d);
}

}  // namespace gdmr
