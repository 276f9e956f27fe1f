// VTK XML UnstructuredGrid (.vtu) output, for ParaView and friends: the mesh plus per-cell quality fields so a
// refinement can be inspected with colour maps and thresholds.
#pragma once
#include <string>
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"
#include "second_order.h"

namespace gdmr {

struct VtuOptions {
  // Default: binary, every array zlib-compressed in VTK's block format (vtkZLibDataCompressor, UInt64 headers)
  // in one raw <AppendedData> section, which ParaView, VTK and meshio read; about 10x smaller than text.
  // ascii = true writes the same arrays as text (diff-able, greppable).
  bool ascii = false;
  // Vertex attributes (row-major, num_attributes per vertex; io/vertex_attributes.h) as point fields
  // "attribute_0", "attribute_1", ...; null: none.
  const std::vector<double>* vertex_attributes = nullptr;
  int num_attributes = 0;
  // -o2: six-node cells (VTK_QUADRATIC_TRIANGLE, 22: corners, then the midpoints of edges 01, 12, 20), the
  // midpoint nodes after the vertices.
  const SecondOrderNodes* second_order = nullptr;
};

// Writes
//   Points    Float64 x 3 (z = 0), every mesh vertex, used or not (then the -o2 midpoints)
//   Cells     VTK_TRIANGLE (5), counter-clockwise as in the mesh, or VTK_QUADRATIC_TRIANGLE (22) with -o2
//   CellData  "quality" Float64 (TriangleShape::quality), "min_angle" Float64 (degrees),
//             "area" Float64 (signed: negative for a clockwise triangle),
//             "region" Float64: the region's attribute, 0 outside every region (what the .ele's -A column and
//             the MSH 2D groups carry)
//             A degenerate triangle gets 0 for both measures rather than NaN, which VTK's ASCII parser rejects.
//   PointData "marker" Int32 (Triangle's rules, io/boundary_markers.h; input markers only when `input` is given;
//             a midpoint node gets its edge's marker),
//             "kind" Int32 (0 input vertex, 1 Steiner vertex on a segment, 2 free vertex, 3 -o2 midpoint),
//             "attribute_<j>" Float64 when VtuOptions::vertex_attributes is given
// Throws InputError when the file cannot be written.
void write_vtu(const std::string& path, const Mesh& m, const Pslg* input, const VtuOptions& o = {});

}  // namespace gdmr
