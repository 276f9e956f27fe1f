// The input of the library API: a planar straight-line graph (core/pslg.h) built from flat arrays, or read from
// Triangle's .poly / .node files; or an existing mesh to refine further (Triangle's -r) from arrays. Nothing here
// checks the geometry; the Mesher validates (and repairs) the PSLG with io/pslg_validate, as the CLI does, so
// errors carry the CLI's messages.
#pragma once
#include <cstdint>
#include <span>
#include <string>

#include "../core/pslg.h"
#include "../triangulate/existing_mesh.h"

namespace gdmr {

// Flat, caller-owned arrays (numpy-friendly: row-major, no padding). Only `vertices` is required.
struct PslgArrays {
  std::span<const double> vertices;          // x0, y0, x1, y1, ...
  std::span<const int> vertex_markers;       // one per vertex, or empty (all 0)
  std::span<const int64_t> segments;         // a0, b0, a1, b1, ...: 0-based vertex ids
  std::span<const int> segment_markers;      // one per segment, or empty (all 0)
  std::span<const double> holes;             // x, y per hole
  std::span<const double> regions;           // x, y, attribute, max_area per region (max_area <= 0: no bound)
  // num_vertex_attributes values per vertex (row-major), or empty: Triangle's .node attributes, interpolated
  // at Steiner points (MeshArrays::vertex_attributes).
  std::span<const double> vertex_attributes;
  int num_vertex_attributes = 0;
};

// Copies the arrays into a Pslg. Without segments it is a point set, triangulated over its convex hull (as a
// .node file is); with segments, the domain is what they enclose (as a .poly). Throws InputError("<input>: ...")
// when an array's length does not fit its layout (an odd coordinate count, a marker array of the wrong length) or
// a vertex id cannot be one (negative or beyond 2^32). Ids beyond the vertex count are left for validation, which
// names the segment.
Pslg pslg_from_arrays(const PslgArrays& a);

// An existing mesh to refine (Triangle's -r; the `triangle` package's triangulate(d, 'r')) as flat arrays: what
// the .node, .ele, .poly and .area files hold.
struct ExistingMeshArrays {
  // vertices with their markers and attributes (the .node); segments, segment_markers and holes (the .poly's:
  // each segment must be an edge of the mesh; without any, the mesh's boundary edges are its segments). Regions
  // are ignored, as -r ignores them.
  PslgArrays pslg;
  std::span<const int64_t> triangles;           // a, b, c per triangle: 0-based vertex ids (the .ele)
  std::span<const double> triangle_attributes;  // one per triangle, or empty
  std::span<const double> triangle_max_area;    // one bound per triangle (<= 0: none), or empty: none (the .area)
};

// Checks the arrays and builds the parts a Mesher refines (MeshSource::from_existing_mesh in api/pipeline.h). Throws
// InputError("<input>: ...") for a length that does not fit (a triangle count not a multiple of 3, attributes or
// bounds not one per triangle, everything pslg_from_arrays refuses), a vertex id that is none, a triangle that
// repeats a vertex, a coordinate or bound that is not a number; the mesh's own faults (inverted triangles, a
// segment that is no edge) come when it is prepared, with the -r messages.
ExistingMeshParts existing_mesh_from_arrays(const ExistingMeshArrays& a);

// Reads a .poly, or a .node when the name ends in ".node" (io/poly_reader.h), keeping every item's file and line
// for error messages. Throws InputError("file:line: problem").
Pslg read_input(const std::string& path);

}  // namespace gdmr
