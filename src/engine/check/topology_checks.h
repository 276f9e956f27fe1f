// The checker's structural checks: array sizes and id ranges, triangle orientation, neighbour links and their
// symmetry, segment marks on both sides of an edge and on the vertices they name, and the Delaunay property of the
// edges (exact incircle).
#pragma once
#include "check_context.h"
#include "quality_checks.h"

namespace gdmr::checks {

// Array sizes and segment endpoint ids. False when the arrays cannot be indexed safely: nothing else may run.
bool check_sizes(CheckContext& cx);
// Every triangle: vertex ids in range and strictly counter-clockwise (into cx.tri_ok), and for each valid one the
// measures and bounds of `quality`, in one pass so that a triangle's messages come out together.
void check_triangles(CheckContext& cx, QualityChecks& quality);
// Every edge: neighbour links, segment marks, boundary edges on segments, local Delaunay. After check_triangles.
void check_edges(CheckContext& cx);
// Every Steiner vertex on a segment lies on it.
void check_vertices(CheckContext& cx);

}  // namespace gdmr::checks
