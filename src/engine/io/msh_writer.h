// gmsh MSH output (ASCII, version 4.1 or 2.2), so a gdmr mesh goes straight into FEM codes that read gmsh files
// (FEniCS/dolfinx through gmshio or meshio, deal.II, MFEM, Firedrake, gmsh itself), with the boundary pieces
// tagged so boundary conditions can be applied to them.
#pragma once
#include <string>

#include "../core/mesh.h"
#include "second_order.h"

namespace gdmr {

enum class MshVersion { k41, k22 };

// What is written (the same content in both versions):
//  * nodes: every mesh vertex, used or not, tag = vertex index + 1, z = 0;
//  * elements: every subsegment once as a 2-node line (type 1), oriented as the edge of the triangle on its
//    side (boundary lines run counter-clockwise around the domain), then every triangle (type 2, counter-
//    clockwise); element tags run from 1, lines first;
//  * 1D physical groups: one per distinct edge marker (Triangle's rule, io/boundary_markers.h: a segment's
//    nonzero marker, 1 on the boundary, else 0), named "marker_<m>"; its tag is the marker itself when
//    the marker is positive (gmsh tags are positive), markers <= 0 get the tags after the largest positive one;
//  * 2D physical groups: without regions one group "domain" (tag 1); with a region table one group per
//    distinct region attribute (triangles outside every region count as attribute 0), named
//    "attribute_<value>", tags 1, 2, ... in increasing attribute order;
//  * $PhysicalNames for all of them. Version 4.1 also has $Entities: one curve per 1D group and one surface per
//    2D group (entity tag = the group's position, bounding box from its nodes, no bounding entities), and the
//    element blocks are those entities; all nodes form one block on the first surface. Version 2.2 gives each
//    element the tags (physical, elementary) with the same entity numbers.
//  * with `second_order` (-o2): the midpoint nodes after the vertices (tags from num_vertices() + 1), lines as
//    3-node lines (type 8: ends, then midpoint) and triangles as 6-node triangles (type 9: corners, then the
//    midpoints of edges 01, 12, 20, gmsh's order).
// Throws InputError when the file cannot be written.
void write_msh(const std::string& path, const Mesh& m, MshVersion version,
               const SecondOrderNodes* second_order = nullptr);

}  // namespace gdmr
