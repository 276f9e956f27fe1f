#include "core/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace gdmr {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_2 P(Vec2 p) { return {p.x, p.y}; }
}  // namespace

int orient2d_exact(Vec2 a, Vec2 b, Vec2 c) {
  return static_cast<int>(CGAL::orientation(P(a), P(b), P(c)));  // LEFT_TURN = 1
}

int incircle_exact(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  // CGAL: ON_POSITIVE_SIDE (1) means inside the circle through a, b, c when they are counter-clockwise.
  return static_cast<int>(CGAL::side_of_oriented_circle(P(a), P(b), P(c), P(d)));
}

}  // namespace gdmr
