#include "existing_mesh_input.h"


namespace gdmr {

namespace {

std::string plural(uint64_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

ExistingMeshFiles existing_mesh_files(const CliOptions& o) {
  ExistingMeshFiles f;
  f.node = o.mesh_base + ".node";
  f.ele = o.mesh_base + ".ele";
  if (o.pslg) f.poly = o.mesh_base + ".poly";
  if (o.regional_areas) f.area = o.mesh_base + ".area";
  return f;
}

std::string describe_existing_input(const ExistingMeshFiles& f, const ExistingMesh& em, const Pslg& pslg) {
  std::string text = f.node + ", " + f.ele;
  if (!f.poly.empty()) text += ", " + f.poly;
  if (!f.area.empty()) text += ", " + f.area;
  const uint64_t subsegments = em.listed_edges + em.boundary_edges;
  text += ": " + plural(em.mesh.num_vertices(), "vertex", "vertices") + ", " +
          plural(em.mesh.num_triangles(), "triangle", "triangles") + ", " +
          plural(em.mesh.segments.size(), "segment", "segments") + " from " +
          plural(subsegments, "subsegment", "subsegments") +
          (f.poly.empty() ? " (the boundary edges)"
                          : " (" + std::to_string(em.listed_edges) + " listed in the .poly, " +
                                std::to_string(em.boundary_edges) + " other boundary edges)");
  if (!f.poly.empty()) text += ", " + plural(pslg.holes.size(), "hole", "holes");
  if (em.area_regions.active) text += ", " + plural(em.mesh.regions.size(), "area region", "area regions");
  return text;
}

std::string describe_reconstruction(uint64_t triangles, const ExistingMesh& em) {
  return plural(triangles, "triangle", "triangles") + ", " +
         (em.flips == 0 ? std::string("constrained Delaunay as read")
                        : "made constrained Delaunay by " + plural(em.flips, "edge flip", "edge flips"));
}

}  // namespace gdmr
