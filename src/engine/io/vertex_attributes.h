// Vertex attributes (the .node file's extra columns: bathymetry, temperature, ...) at every mesh vertex, by
// Triangle's rule of linear interpolation, computed on the host after refinement:
//  * an input vertex keeps its own attributes;
//  * a Steiner point on a segment gets the linear interpolation of the segment's end attributes along it (as
//    Triangle, which interpolates between the ends of the subsegment it splits: for attributes that are linear
//    along the segment the same value);
//  * any other Steiner point gets the barycentric (linear) interpolation of the three vertices of the triangle
//    of the *initial* triangulation that contains it (input vertices and, with -D, points on segments; their
//    attributes known by the two rules above). Triangle interpolates in the triangle whose circumcentre it
//    inserts, at the time of insertion; both reproduce an attribute that is a linear function of x and y exactly
//    (to rounding) at every vertex. For other fields the values differ in detail, as the meshes do.
// Without the initial mesh (initial == nullptr) free Steiner points get 0.
#pragma once
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"

namespace gdmr {

// Row-major: m.num_vertices() rows of input.num_point_attrs values. Empty when the input has no attributes.
// `initial` is the mesh refinement started from (the refined mesh m appends to its vertices).
std::vector<double> vertex_attributes(const Mesh& m, const Pslg& input, const Mesh* initial);

}  // namespace gdmr
