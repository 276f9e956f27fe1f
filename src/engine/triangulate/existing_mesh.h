// The starting mesh when an existing mesh is refined (Triangle's -r): name.node + name.ele, with -p name.poly,
// with -a (no number) name.area, or the same from arrays (api/input.h, Python's gdmr.triangulate(d, 'r')). Like
// Triangle's reconstruct step, it turns a bare triangle list into what the refinement needs (see core/mesh.h,
// refine/segment_rules.h):
//  * subsegments: every edge the .poly lists (each must be an edge of the mesh) and every boundary edge of the
//    mesh (marker 1 unless the .poly lists it), marked in tri_seg on both sides;
//  * segments: consecutive subsegments that are collinear (within rounding) and share a marker are joined back
//    into one straight segment, so a vertex in the middle of a straight segment is a Steiner point on it
//    (vert_kind = its segment) and the segment ends are input vertices (GDMR_VERT_INPUT). That is the state the
//    first run left them in, so concentric-shell splits and the small-angle exemption work as they did there.
//    Other vertices are GDMR_VERT_FREE; all of them stay points[0 .. n) in file order (num_input_vertices = n);
//  * the constrained Delaunay property: Lawson flips (the CPU backend's flip code) of unconstrained edges;
//  * regions: the .ele's first attribute as mesh_reader.h makes it, and with an .area file one region per
//    (attribute, area) pair so that each triangle carries its own bound and its children inherit it.
// The .poly's holes are not carved again (the mesh already lacks them, as Triangle assumes); a hole that lies
// inside the mesh is dropped with a warning. Its regions are ignored, as Triangle ignores them with -r.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"
#include "../io/mesh_reader.h"

namespace gdmr {

struct ExistingMeshFiles {
  std::string node, ele;
  std::string poly;  // "" for none (-r without -p): only the mesh's boundary edges become subsegments
  std::string area;  // "" for none: no per-triangle area bounds
};

// With an .area file the refinement works on one region per (attribute, area) pair, a table that means nothing
// to the reader of an output file (a .poly would list a region per original triangle). The files show the
// attribute-only table instead: show_attribute_regions swaps it in before writing, restore_area_regions swaps
// the refinement's table back (for --check, which tests the per-triangle bounds).
struct AreaRegionTables {
  bool active = false;                   // an .area file was read
  std::vector<Region> attribute_regions; // one per distinct .ele attribute (empty: the .ele has none)
  std::vector<uint32_t> attribute_of;    // per refinement region: its attribute region, or GDMR_NONE
  std::vector<Region> saved_regions;     // the refinement's tables while the attribute ones are shown
  MeshArray<uint32_t> saved_tri_region;
};
void show_attribute_regions(Mesh& m, AreaRegionTables& t);
void restore_area_regions(Mesh& m, AreaRegionTables& t);

struct ExistingMesh {
  Mesh mesh;  // ready for a Refiner
  // What the writers and the checker take from an input: vertex markers and attributes, the numbering (0 or 1),
  // the segments (the same table as mesh.segments, with their .poly lines) and the holes kept.
  Pslg pslg;
  double domain_area = 0;
  uint64_t flips = 0;           // Lawson flips that made the mesh constrained Delaunay (0 for a gdmr mesh)
  uint64_t listed_edges = 0;    // subsegments the .poly listed
  uint64_t boundary_edges = 0;  // boundary edges the .poly did not list (marker 1)
  bool triangle_attributes = false;  // the .ele has attributes: the output .ele carries them on
  AreaRegionTables area_regions;
  std::vector<std::string> warnings;
};

// -r's input once read, from files (read_existing_mesh) or arrays (api/input.h): the mesh as io/mesh_reader.h
// makes it, what its files held besides it, the .poly's segments and holes and the .area's bounds. `node` and
// `ele` are what messages name: the files, or "<input>" for arrays.
struct ExistingMeshParts {
  Mesh mesh;
  TriangleMeshFileInfo info;
  bool has_poly = false;
  Pslg poly;                 // with has_poly: segments (mesh edges) and holes; its vertices are the mesh's
  std::vector<double> area;  // one bound per triangle (-1: none), or empty: no per-triangle bounds
  std::string node = "<input>", ele = "<input>";
};

// Throws InputError "file:line: problem" for bad files: everything mesh_reader.h and poly_reader.h refuse, an
// inverted or degenerate triangle, a .poly segment that is not an edge of the mesh (or whose ends coincide), a
// .poly whose vertices differ from the mesh's, a bad .area file (area_reader.h), and a mesh whose flips do not
// end (overlapping triangles).
ExistingMesh read_existing_mesh(const ExistingMeshFiles& files);
// The reconstruction itself, for parts read or built elsewhere; the same errors from the mesh and the segments.
ExistingMesh prepare_existing_mesh(ExistingMeshParts parts);

}  // namespace gdmr
