// Coarsening: once refinement has met the bounds, remove the Steiner points the bounds do not need.
//
// Refinement only ever adds points, and a parallel schedule adds some that a perfect order would not have; on
// graded meshes (an angle bound alone) many free Steiner points can go without any triangle breaking a bound.
// Sweeps over the free Steiner points (not on a segment, not input vertices), fewest triangles around first:
//   removal   a point whose star, retriangulated (Delaunay) without it, meets every bound goes: 2 triangles fewer;
//   collapse  a point and a free neighbour are both removed and one point put in on the edge between them (at
//             1/2, then 0.35, 0.65, 0.2, 0.8 of the way), the one whose new triangles' worst radius-edge ratio is
//             least among those that meet every bound: 2 triangles fewer.
// until a sweep changes nothing (at most kMaxSweeps). Every new triangle must meet the same tests classify-
// triangles applies (the angle bound, -a, regional bounds, the sizing field; none is exempt), every edit keeps the
// mesh constrained Delaunay (conforming Delaunay under -D) with exact predicates, and segments and input vertices
// stay as they are, so the result meets every bound the refined mesh met, with fewer triangles. Serial and
// deterministic on the host mesh every backend delivers, so the meshes stay the same across backends.
//
// A stage of its own after refinement (api/pipeline.h runs it when refinement met the bounds), not a pass of the
// refinement loop: it works on the mesh in host memory, whichever backend refined it.
#pragma once
#include "../core/mesh.h"
#include "../core/refine_options.h"
#include "../core/refine_report.h"

namespace gdmr {

inline constexpr uint32_t kMaxCoarsenSweeps = 4;

// Whether the coarsening runs after a refinement that ended with `r`: the bounds must hold, and the options ask
// for it (RefineOptions::coarsen_on). The pipeline and the viewer both decide by this.
inline bool coarsening_due(const RefineReport& r, const RefineOptions& opt) { return meets_bounds(r) && opt.coarsen_on(); }

// Coarsens `m` (a refined mesh meeting opt's bounds) in place; with `census`, the census of the result as
// classify-triangles takes it (the serial reference's). Works in the scaled frame the refiner would use
// (refine/scaled_frame.h), so inputs far from 1 in magnitude are judged as refinement judged them, and gives the
// input vertices back bit for bit.
CoarsenReport coarsen(Mesh& m, const RefineOptions& opt, TriangleCensus* census = nullptr);

}  // namespace gdmr
