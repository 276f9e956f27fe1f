// The starting mesh for refinement: the constrained Delaunay triangulation of the PSLG (Triangle's -p), or a
// conforming Delaunay triangulation (-D, the paper's start: Delaunay triangulation of the input vertices with
// missing segments split until each is a chain of mesh edges). Triangles outside the domain and inside holes are
// removed by flooding from the convex hull (unless -c) and from each hole point up to segments; regional
// attributes and area constraints flood the same way.
#pragma once
#include <string>
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"

namespace gdmr {

struct TriangulateOptions {
  bool conforming = false;   // -D: start from the Delaunay triangulation of the vertices, recover segments by splitting
  bool convex_hull = false;  // -c: keep the convex hull (its boundary edges become segments, marker 1)
  // A segment with the exterior or a hole on both sides is dropped with a warning, as Triangle does (it lists it
  // in InitialTriangulation::dropped_segments); false (--strict-segments): refused.
  bool drop_stray_segments = true;
};

struct InitialTriangulation {
  Mesh mesh;
  double domain_area = 0;              // area of the meshed domain (checked against the refined mesh)
  std::vector<std::string> warnings;   // e.g. a region point outside the domain
  // Input segments left out of the mesh (outside the domain), increasing: mesh.segments no longer has them and
  // the segment ids in the mesh count without them. drop_segments() makes the Pslg match.
  std::vector<uint32_t> dropped_segments;
};

// Removes the segments `ids` (increasing, as InitialTriangulation::dropped_segments) from `pslg`, so that its
// segments are again the mesh's input segments (the checker and the writers compare the two).
void drop_segments(Pslg& pslg, const std::vector<uint32_t>& ids);

// Throws InputError for a hole or region outside the domain, a hole on a segment, or an empty domain.
InitialTriangulation triangulate(const Pslg& pslg, const TriangulateOptions& opt);

}  // namespace gdmr
