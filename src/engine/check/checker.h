// Independent validation of a finished (or intermediate) mesh: topology, orientation, the Delaunay property,
// conformity to the input PSLG, and the quality/area bounds the user asked for. Used by the tests after every
// backend run and by the CLI's --check. It trusts nothing the refiner computed: every decision is re-derived from
// the vertex coordinates with the exact predicates.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"

namespace gdmr {

class SizingGrid;

struct CheckOptions {
  // Every unconstrained interior edge locally Delaunay: the apex across it is not strictly inside the circumcircle
  // (exact incircle; cocircular is fine).
  bool delaunay = true;
  // Constrained (segment) edges must be locally Delaunay too: a truly Delaunay mesh, as Triangle's -D makes.
  bool conforming = false;
  // A boundary edge (no neighbour) must lie on an input segment. Off for convex-hull meshes of a bare point set.
  bool boundary_must_be_segment = true;

  // > 0: every triangle's smallest angle >= this, minus angle_tol_deg (acos rounding), unless exempt: its shortest
  // edge joins points on two segments that share an endpoint where they meet at an angle below small_angle_deg.
  double min_angle_deg = -1;
  double small_angle_deg = 60;
  double angle_tol_deg = 1e-9;

  // > 0: every triangle's area <= this. With regional_areas, regions[tri_region].max_area (when > 0) bounds the
  // triangles of that region as well (the tighter bound applies, as in Triangle). area_tol is relative slack for
  // the refiner having computed the same area with a different rounding.
  double max_area = -1;
  bool regional_areas = false;
  // When set: every triangle's area <= the sizing field's bound at its centroid (refine/sizing_field.h) as well.
  const SizingGrid* sizing = nullptr;
  double area_tol = 1e-12;

  // > 0: the total area must equal this within rel_area_tol (relative).
  double expected_area = -1;
  double rel_area_tol = 1e-9;

  // When set: every pslg segment appears in the mesh's segment table and every table segment is covered by a
  // chain of mesh edges from its a to b, all carrying its id in tri_seg; no triangle contains a hole point.
  // Pslg vertex ids are mesh vertex ids (points[0 .. num_input_vertices) are the input in input order).
  const Pslg* pslg = nullptr;

  size_t max_messages = 20;  // errors beyond this are counted, not described

  // Worker threads for the per-triangle, per-edge and per-vertex passes; 0: std::thread::hardware_concurrency().
  // A mesh of fewer than parallel_min_triangles triangles is checked on the calling thread. The report does not
  // depend on either: the passes cut the mesh into fixed chunks (check/parallel_chunks.h) and merge their
  // messages, counts and sums in chunk order, so messages come out exactly as from a serial loop.
  unsigned threads = 0;
  size_t parallel_min_triangles = 100000;
};

struct CheckReport {
  bool ok = true;
  std::vector<std::string> errors;  // the first max_messages problems, each naming the item and what is wrong
  uint64_t num_errors = 0;
  uint64_t exempt_triangles = 0;  // below min_angle_deg but allowed by the small-input-angle exemption
  // Measures over the valid (counter-clockwise) triangles.
  double min_angle_deg = 0, max_angle_deg = 0, max_radius_edge = 0, mean_quality = 0;
  double area = 0, min_area = 0, max_area_found = 0;

  // All error messages joined by newlines (handy in test failure output).
  std::string summary() const;
};

// Structural checks always run: array sizes; vertex ids in range; every triangle strictly counter-clockwise;
// neighbour links valid and symmetric with reversed endpoints; tri_seg equal on both sides of an edge and a valid
// segment id whose segment both edge endpoints lie on; boundary edges on segments (see above); a vertex whose
// vert_kind is segment s lies on s. "Lies on" means within 1e-9 of the segment's length of its line (plus a few
// ulps of the coordinates) and between its endpoints. O(n), except the hole test (O(n log holes)).
CheckReport check_mesh(const Mesh& m, const CheckOptions& opt);

}  // namespace gdmr
