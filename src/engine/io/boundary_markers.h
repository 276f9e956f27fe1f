// Triangle's boundary-marker rules, in one place, for every writer (.node/.poly/.edge, VTU, MSH) and the API's
// arrays, so a boundary condition applied by marker finds the same vertices and edges whichever file it reads.
//
// The rules (Triangle's documentation, "Boundary Markers"):
//  edges (output .poly subsegments, .edge, MSH lines):
//    * an edge that is part of a segment with a nonzero marker gets that marker;
//    * otherwise an edge on the boundary of the mesh (one triangle only: the outer boundary, hole boundaries,
//      the convex hull of a point set) gets 1;
//    * otherwise 0 (interior edges, and interior segments marked 0).
//  vertices (output .node):
//    * an input vertex with a nonzero input marker keeps it;
//    * otherwise a vertex on a segment with a nonzero marker gets it: a Steiner point on a segment gets its
//      segment's marker, an input vertex that ends one or more such segments the marker of the first of them in
//      input order (Triangle says "chosen arbitrarily"; it keeps the first segment inserted, in input order);
//      input vertices that lay inside a segment are segment ends here, since validation splits the segment there;
//    * otherwise a vertex on the boundary of the mesh gets 1;
//    * otherwise 0.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"

namespace gdmr {

// The marker of every mesh vertex. `input` supplies the input vertices' own markers (null: all 0).
std::vector<int> vertex_markers(const Mesh& m, const Pslg* input);

// The marker of the edge `edge_ref` (either side of it).
int edge_marker(const Mesh& m, uint32_t edge_ref);

}  // namespace gdmr
