// Reads a mesh back from Triangle's .node/.ele pair: for tests of the writers and for refining an existing mesh
// (-r). The files carry no segment information, so every vertex comes back GDMR_VERT_FREE and no edge is a
// subsegment.
#pragma once
#include <string>
#include <vector>

#include "../core/mesh.h"

namespace gdmr {

// What the files hold beyond the Mesh arrays.
struct TriangleMeshFileInfo {
  int first_index = 1;                           // numbering of the .node file (its first vertex's index)
  int num_point_attrs = 0;
  std::vector<std::vector<double>> point_attrs;  // per vertex (empty inner vectors when none)
  std::vector<int> point_markers;                // per vertex, 0 when the file has no marker column
  int num_triangle_attrs = 0;
  std::vector<double> triangle_attrs;            // first attribute of each triangle (empty when none)
};

// Reads Triangle's formats: '#' starts a comment, blank lines are skipped, extra columns are ignored.
// .node: "<#vertices> <dim=2> <#attributes> <#markers 0|1>" then "i x y [attrs] [marker]".
// .ele:  "<#triangles> <3|6 nodes> <#attributes>" then "i a b c [...] [attrs]" (6-node triangles: corners first).
// The numbering (0- or 1-based) is the .node's first vertex index; the .ele uses the same.
//  * A file whose triangles are mostly clockwise is turned counter-clockwise as a whole (the layout requires
//    CCW); isolated clockwise (inverted) triangles are kept as listed, to keep the orientation consistent.
//  * points[0 .. n) are all the vertices and num_input_vertices = n: refining a mesh treats its vertices as the
//    input, though all of them are GDMR_VERT_FREE since nothing says which lie on a segment.
//  * Triangle attributes (the first one) become a region table: one Region per distinct value (seeded at the
//    centroid of its first triangle, no area bound) and tri_region pointing at it, so writing with -A
//    reproduces them. Without attributes every tri_region is GDMR_NONE.
//  * Neighbours are linked (link_neighbours).
// Errors are InputError "file:line: what is wrong".
Mesh read_triangle_mesh(const std::string& node_path, const std::string& ele_path,
                        TriangleMeshFileInfo* info = nullptr);

// The reader's steps after parsing, for a triangle list that did not come from files (api/input.h's arrays):
// `corners` holds a, b, c per triangle, ids the caller has checked (in range, three distinct); `attrs` one
// attribute per triangle or none. The result is as read_triangle_mesh's: a clockwise list turned around as a
// whole, the attributes as a region table, neighbours linked (InputError "<name>: ..." where three triangles
// share an edge or two run it the same way).
Mesh triangle_mesh(MeshArray<Vec2> points, const std::vector<uint32_t>& corners, const std::vector<double>& attrs,
                   const std::string& name);

}  // namespace gdmr
