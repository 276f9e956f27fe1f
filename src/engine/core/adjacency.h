// Builds triangle adjacency (tri_n) from the vertex lists alone. Used by the triangulator after it exports a
// mesh, by readers of .ele files and by tests that build meshes by hand.
#pragma once
#include "mesh.h"

namespace gdmr {

// Fills m.tri_n (resized to 3 entries per triangle): edge i of triangle t gets GDMR_EDGE_REF(t', j) where edge j
// of t' runs the other way between the same two vertices, or GDMR_NONE when no triangle does (domain boundary).
// O(n) plus a sort of each vertex's out-edges, so millions of triangles take well under a second.
// Throws std::runtime_error naming the triangles involved when the input is not an oriented 2-manifold: a vertex
// id out of range, a triangle repeating a vertex, or a directed edge used twice (two triangles with inconsistent
// orientation, or an edge shared by more than two triangles — with three, two must agree in direction).
void link_neighbours(Mesh& m);

}  // namespace gdmr
