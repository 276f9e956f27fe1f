// Sizing-field inputs in Triangle's file formats: the size is the first vertex attribute.
//   read_size_points("f.node")       point sources: each vertex asks for edge length `attribute` around it
//   read_size_mesh("bg", ...)        a background mesh bg.node + bg.ele, linear sizes on its triangles
// Errors are InputError naming the file (and line where one is to blame).
#pragma once
#include <string>
#include <vector>

#include "../core/mesh.h"
#include "../core/sizing_spec.h"

namespace gdmr {

std::vector<SizeSource> read_size_points(const std::string& node_path);

// Fills `mesh` with the background mesh and `sizes` with one size per vertex.
void read_size_mesh(const std::string& base, Mesh& mesh, std::vector<double>& sizes);

}  // namespace gdmr
