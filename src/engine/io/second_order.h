// Six-node (second-order) triangles, Triangle's -o2: one extra node at the midpoint of every edge, shared by the
// two triangles of an interior edge. The writers (.node/.ele, MSH, VTU) number the midpoints after every mesh
// vertex, in the order they are made here: triangles in order, and in each the edges opposite corners 0, 1, 2,
// an edge getting its node from the first triangle that reaches it.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/mesh.h"

namespace gdmr {

struct SecondOrderNodes {
  uint32_t first = 0;              // number of the first midpoint node (= the mesh's vertex count)
  std::vector<Vec2> points;        // midpoint i is node first + i
  std::vector<uint32_t> edge;      // the edge reference each midpoint lies on (its ends: m.org, m.dst)
  // 3 per triangle: the node on the edge opposite corner j (Triangle's .ele order: corners, then the midpoints
  // opposite corners 0, 1, 2).
  std::vector<uint32_t> opposite;

  // The node on edge (v[i], v[i+1]) of triangle t, i.e. opposite corner (i+2)%3 (gmsh's and VTK's order for
  // quadratic triangles is corners, then the midpoints of edges 01, 12, 20).
  uint32_t on_edge(uint32_t t, uint32_t i) const { return opposite[3 * t + (i + 2) % 3]; }
};

SecondOrderNodes second_order_nodes(const Mesh& m);

// Attributes (row-major, na per node) of the midpoints: the mean of their edge's ends, the linear interpolation
// Triangle uses. `vertex_attrs` holds na values per mesh vertex.
std::vector<double> midpoint_attributes(const Mesh& m, const SecondOrderNodes& so,
                                        const std::vector<double>& vertex_attrs, int na);

}  // namespace gdmr
