// A finished (or intermediate) mesh as flat arrays, the shape numpy and most FEM codes want, with the same
// conventions as Triangle's output files (io/triangle_writer.h) but 0-based throughout.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"

namespace gdmr {

struct MeshArrays {
  // x, y per vertex: the input vertices first, in input order, then the Steiner points.
  std::vector<double> vertices;
  // Per vertex: Triangle's boundary-marker rules (io/boundary_markers.h): a nonzero input marker, else the
  // marker of a nonzero-marked segment it lies on, else 1 on the boundary, else 0.
  std::vector<int> vertex_markers;
  // Per vertex, num_vertex_attributes values (row-major): the input's vertex attributes, interpolated linearly
  // at Steiner points as Triangle does (io/vertex_attributes.h).
  std::vector<double> vertex_attributes;
  int num_vertex_attributes = 0;
  // 3 vertex ids per triangle, counter-clockwise.
  std::vector<uint32_t> triangles;
  // 3 per triangle: neighbour j lies opposite vertex j (Triangle's .neigh); -1 on the boundary.
  std::vector<int32_t> neighbours;
  // 2 vertex ids per subsegment (each once, in the order of the .poly output), and its marker (Triangle's edge
  // rule: the segment's nonzero marker, else 1 on the boundary, else 0).
  std::vector<uint32_t> segments;
  std::vector<int> segment_markers;
  // Per triangle: its region's attribute (0 outside every region; Triangle's -A).
  std::vector<double> triangle_attributes;
  uint32_t num_input_vertices = 0;

  size_t num_vertices() const { return vertices.size() / 2; }
  size_t num_triangles() const { return triangles.size() / 3; }
  size_t num_segments() const { return segments.size() / 2; }
};

// `input` (the validated PSLG the mesh was made from) supplies the input vertices' markers; may be null (then 0).
// `initial` (the mesh refinement started from) lets free Steiner points get interpolated attributes; null: 0.
MeshArrays mesh_arrays(const Mesh& m, const Pslg* input, const Mesh* initial = nullptr);

// Subsegments in the mesh, each counted once.
uint64_t count_subsegments(const Mesh& m);

}  // namespace gdmr
