// CGAL's 2D Delaunay refinement (Delaunay_mesher_2 with Delaunay_mesh_size_criteria_2), driven from the same
// Pslg gdmr reads, as the reference the serial backend is compared against.
//
// How gdmr's bounds map onto CGAL's criteria (CGAL 5.5, <CGAL/Delaunay_mesh_size_criteria_2.h>):
//  * shape: CGAL's first parameter b is a lower bound on sin^2 of the smallest angle (the code computes
//    q = (2A)^2 / (l_max^2 l_mid^2) = sin^2(theta_min) and calls a face bad when q < b). The manual states the
//    same thing as B = sqrt(1 / (4 b)) bounding circumradius / shortest edge. So b = sin^2(theta): 0.125 is
//    20.70 degrees (CGAL's default and its termination guarantee), 0.25 is 30 degrees.
//  * size: CGAL's second parameter bounds the LONGEST EDGE of every triangle, not its area. We pass the edge of
//    the equilateral triangle whose area is gdmr's area bound, s = sqrt(4 a / sqrt 3). Every triangle with all
//    edges <= s has area <= a (the equilateral one is the largest), so CGAL's criterion is strictly tighter than
//    gdmr's and yields more triangles for the same nominal bound: compare time per triangle, not only totals.
#pragma once
#include <cstdint>
#include <string>

#include "core/mesh.h"
#include "core/pslg.h"

namespace gdmr::bench {

// sin^2(theta): CGAL's shape parameter for a smallest-angle bound in degrees.
double cgal_shape_bound(double min_angle_deg);
// Edge length of the equilateral triangle of area `area` (<= 0: 0, which CGAL reads as "no size bound").
double equilateral_edge(double area);

struct CgalMeshOptions {
  double min_angle_deg = 20.7;
  double max_edge = 0;        // CGAL's size bound on edge length; 0 = none
  double time_limit_s = 300;  // CPU seconds: CGAL has no termination guarantee above ~20.7 degrees
  uint64_t max_vertices = 0;  // and/or after this many vertices (0 = no cap)
};

struct CgalMeshResult {
  Mesh mesh;                  // the in-domain triangles converted to gdmr's layout (points + tri_v only)
  double seconds_insert = 0;  // wall time building the constrained Delaunay triangulation (vertices + constraints)
  double seconds_mesh = 0;    // Delaunay_mesher_2: marking the domain from the seeds, then refinement
  double cpu_insert = 0, cpu_mesh = 0;  // the same two phases in thread CPU time
  uint64_t triangles = 0;               // faces in the domain
  uint64_t vertices = 0;                // all vertices of the triangulation
  bool finished = true;                 // false when the time limit or vertex cap stopped the mesher
  std::string status;                   // "done", or what stopped it
};

// Inserts the PSLG's vertices and segments into a CGAL constrained Delaunay triangulation and refines it,
// using the PSLG's hole points as CGAL seeds with mark = false (faces reachable from a hole point without
// crossing a constraint, and the unbounded component, are outside the domain), so the meshed domain is the one
// gdmr's triangulate() floods. Region points are ignored (the benchmarks use no regional constraints).
// The mesh conversion is not timed.
CgalMeshResult cgal_mesh(const Pslg& pslg, const CgalMeshOptions& opt);

}  // namespace gdmr::bench
