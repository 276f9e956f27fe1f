#include "triangulate/existing_mesh.h"

#include <algorithm>
#include <map>
#include <utility>

#include "core/error.h"
#include "core/geometry.h"
#include "core/mesh_ops.h"
#include "core/predicates.h"
#include "io/area_reader.h"
#include "io/mesh_reader.h"
#include "io/poly_reader.h"
#include "triangulate/segment_chains.h"

namespace gdmr {
namespace {

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

// The layout needs counter-clockwise triangles; mesh_reader already turned a clockwise file around as a whole,
// so a triangle that is still not counter-clockwise is inverted or flat, and refining around it would be
// meaningless.
void require_counterclockwise(const Mesh& m, const std::string& ele, int first_index) {
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    const int o = orient2d(m.points[m.v(t, 0)], m.points[m.v(t, 1)], m.points[m.v(t, 2)]);
    if (o > 0) continue;
    throw InputError(ele + ": triangle " + std::to_string(t + first_index) + " (vertices " +
                     std::to_string(m.v(t, 0) + first_index) + ", " + std::to_string(m.v(t, 1) + first_index) +
                     ", " + std::to_string(m.v(t, 2) + first_index) + ") is " +
                     (o == 0 ? "degenerate: its corners are collinear"
                             : "inverted: its orientation is the opposite of the other triangles'"));
  }
}

// Every edge of the mesh by its (unordered) endpoints, sorted for lookup: a vector sorts faster and takes less
// memory than a hash map of the same million entries.
class EdgeIndex {
 public:
  explicit EdgeIndex(const Mesh& m) {
    entries_.reserve(3 * size_t(m.num_triangles()));
    for (uint32_t t = 0; t < m.num_triangles(); ++t)
      for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t e = GDMR_EDGE_REF(t, i);
        const uint32_t tw = m.twin(e);
        if (tw == GDMR_NONE || e < tw) entries_.push_back({edge_key(m.org(e), m.dst(e)), e});
      }
    std::sort(entries_.begin(), entries_.end());
  }
  // The edge joining a and b (either side), or GDMR_NONE.
  uint32_t find(uint32_t a, uint32_t b) const {
    const uint64_t k = edge_key(a, b);
    auto it = std::lower_bound(entries_.begin(), entries_.end(), std::pair<uint64_t, uint32_t>{k, 0});
    return it != entries_.end() && it->first == k ? it->second : GDMR_NONE;
  }

 private:
  std::vector<std::pair<uint64_t, uint32_t>> entries_;
};

// The .poly's vertices, when it lists any, must be the mesh's: its segments number them.
void require_same_vertices(const Pslg& poly, const Mesh& m, const std::string& node) {
  if (poly.points.size() != m.points.size()) {
    const SourceLine at = poly.point_lines.empty() ? SourceLine{poly.source, 1} : poly.point_lines.front();
    input_error(at, "the .poly lists " + std::to_string(poly.points.size()) + " vertices, the mesh (" + node +
                        ") has " + std::to_string(m.points.size()) + "; with -r its vertices must be the mesh's or none");
  }
  for (size_t v = 0; v < m.points.size(); ++v)
    if (!(poly.points[v] == m.points[v])) {
      const SourceLine at = v < poly.point_lines.size() ? poly.point_lines[v] : SourceLine{poly.source, 0};
      input_error(at, "vertex " + std::to_string(v + poly.first_index) + " is not at the mesh's vertex " +
                          std::to_string(v + poly.first_index) + " (" + node + ")");
    }
}

// The .poly's segments (each must be a mesh edge) and then every boundary edge it does not list.
std::vector<Subsegment> collect_subsegments(const Mesh& m, const Pslg* poly, const std::string& ele,
                                            std::vector<uint32_t>& edge_of, ExistingMesh& out) {
  std::vector<Subsegment> subs;
  std::vector<uint8_t> taken(4 * size_t(m.num_triangles()), 0);
  auto take = [&](uint32_t e) {
    taken[e] = 1;
    if (m.twin(e) != GDMR_NONE) taken[m.twin(e)] = 1;
  };
  if (poly) {
    const EdgeIndex edges(m);
    for (size_t i = 0; i < poly->segments.size(); ++i) {
      const Segment& g = poly->segments[i];
      const SourceLine at = i < poly->segment_lines.size() ? poly->segment_lines[i] : SourceLine{poly->source, 0};
      const std::string name = "segment " + std::to_string(i + poly->first_index) + " (vertices " +
                               std::to_string(g.a + poly->first_index) + ", " + std::to_string(g.b + poly->first_index) + ")";
      if (g.a == g.b) input_error(at, name + " has both ends at the same vertex");
      const uint32_t e = edges.find(g.a, g.b);
      if (e == GDMR_NONE) input_error(at, name + " is not an edge of the mesh (" + ele + ")");
      if (taken[e]) {
        out.warnings.push_back(where(at) + ": " + name + " is listed twice; the repeat is ignored");
        continue;
      }
      take(e);
      subs.push_back(Subsegment{g.a, g.b, g.marker, at});
      edge_of.push_back(e);
    }
    out.listed_edges = subs.size();
  }
  for (uint32_t e = 0; e < taken.size(); ++e) {
    if ((e & 3) == 3 || taken[e] || m.twin(e) != GDMR_NONE) continue;
    subs.push_back(Subsegment{m.org(e), m.dst(e), 1, SourceLine{ele, 0}});
    edge_of.push_back(e);
    ++out.boundary_edges;
  }
  return subs;
}

// Regions for the .area bounds: one per (attribute region, area) pair, so every triangle keeps its own bound and
// the triangles that replace it inherit the bound with the region.
void apply_area_bounds(Mesh& m, const std::vector<double>& area, AreaRegionTables& t) {
  t.active = true;
  t.attribute_regions = m.regions;
  std::map<std::pair<uint32_t, double>, uint32_t> region_of;
  std::vector<Region> regions;
  for (uint32_t tri = 0; tri < m.num_triangles(); ++tri) {
    const uint32_t attr = m.tri_region[tri];
    auto [it, fresh] = region_of.try_emplace({attr, area[tri]}, static_cast<uint32_t>(regions.size()));
    if (fresh) {
      const Vec2 c = (m.points[m.v(tri, 0)] + m.points[m.v(tri, 1)] + m.points[m.v(tri, 2)]) * (1.0 / 3.0);
      regions.push_back(Region{c, attr == GDMR_NONE ? 0.0 : m.regions[attr].attribute, area[tri]});
      t.attribute_of.push_back(attr);
    }
    m.tri_region[tri] = it->second;
  }
  m.regions = std::move(regions);
}

// Holes are not carved again; one inside the mesh would make the checker (and a later -p run of the written
// .poly) see a hole where there are triangles, so it is dropped.
void keep_holes_outside(const Mesh& m, const Pslg& poly, ExistingMesh& out) {
  // One pass over the triangles for all holes; a bounding-box test keeps the exact predicates for the few
  // triangles near a hole.
  std::vector<uint8_t> inside(poly.holes.size(), 0);
  for (uint32_t t = 0; t < m.num_triangles() && !poly.holes.empty(); ++t) {
    const Vec2 a = m.points[m.v(t, 0)], b = m.points[m.v(t, 1)], c = m.points[m.v(t, 2)];
    const double x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
    const double y0 = std::min({a.y, b.y, c.y}), y1 = std::max({a.y, b.y, c.y});
    for (size_t h = 0; h < poly.holes.size(); ++h) {
      const Vec2 p = poly.holes[h].p;
      if (inside[h] || p.x < x0 || p.x > x1 || p.y < y0 || p.y > y1) continue;
      inside[h] = orient2d(a, b, p) >= 0 && orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0;
    }
  }
  for (size_t h = 0; h < poly.holes.size(); ++h) {
    const SourceLine at = h < poly.hole_lines.size() ? poly.hole_lines[h] : SourceLine{poly.source, 0};
    if (inside[h]) {
      out.warnings.push_back(where(at) + ": hole " + std::to_string(h + poly.first_index) +
                             " lies inside the mesh; ignored (refining with -r carves no holes)");
      continue;
    }
    out.pslg.holes.push_back(poly.holes[h]);
    out.pslg.hole_lines.push_back(at);
  }
}

// Lawson flips with the CPU backend's flip code until every unconstrained edge is locally Delaunay. On a valid
// triangulation they end; a cap turns overlapping triangles (where they may not) into an input error.
uint64_t make_constrained_delaunay(Mesh& m, const std::string& ele) {
  std::vector<uint32_t> dirty;
  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t e = GDMR_EDGE_REF(t, i);
      if (m.twin(e) != GDMR_NONE && e < m.twin(e)) dirty.push_back(e);
    }
  const uint64_t cap = 100 * uint64_t(m.num_triangles()) + 1000000;
  uint64_t flips = 0;
  while (!dirty.empty()) {
    const uint32_t e = dirty.back();
    dirty.pop_back();
    if (!edge_needs_flip(m, e)) continue;
    flip_edge(m, e, dirty);
    if (++flips > cap)
      throw InputError(ele + ": the mesh does not become Delaunay after " + std::to_string(cap) +
                       " edge flips: its triangles overlap");
  }
  return flips;
}

}  // namespace

void show_attribute_regions(Mesh& m, AreaRegionTables& t) {
  if (!t.active || !t.saved_tri_region.empty()) return;
  t.saved_tri_region = m.tri_region;
  t.saved_regions = std::move(m.regions);
  m.regions = t.attribute_regions;
  for (uint32_t& r : m.tri_region) r = r == GDMR_NONE ? GDMR_NONE : t.attribute_of[r];
}

void restore_area_regions(Mesh& m, AreaRegionTables& t) {
  if (!t.active || t.saved_tri_region.empty()) return;
  m.tri_region = std::move(t.saved_tri_region);
  m.regions = std::move(t.saved_regions);
  t.saved_tri_region.clear();
  t.saved_regions.clear();
}

ExistingMesh read_existing_mesh(const ExistingMeshFiles& f) {
  ExistingMeshParts parts;
  parts.node = f.node;
  parts.ele = f.ele;
  parts.mesh = read_triangle_mesh(f.node, f.ele, &parts.info);
  const Mesh& m = parts.mesh;
  if (!f.area.empty()) parts.area = read_area_file(f.area, m.num_triangles(), parts.info.first_index);
  if (!f.poly.empty()) {
    parts.has_poly = true;
    parts.poly = read_pslg(f.poly);
    require_same_vertices(parts.poly, m, f.node);
  }
  return prepare_existing_mesh(std::move(parts));
}

ExistingMesh prepare_existing_mesh(ExistingMeshParts parts) {
  ExistingMesh out;
  out.mesh = std::move(parts.mesh);
  Mesh& m = out.mesh;
  const TriangleMeshFileInfo& info = parts.info;
  require_counterclockwise(m, parts.ele, info.first_index);
  out.triangle_attributes = info.num_triangle_attrs > 0;
  if (!parts.area.empty()) apply_area_bounds(m, parts.area, out.area_regions);

  const Pslg& poly = parts.poly;
  std::vector<uint32_t> edge_of;
  const std::vector<Subsegment> subs =
      collect_subsegments(m, parts.has_poly ? &poly : nullptr, parts.ele, edge_of, out);
  JoinedSegments joined = join_subsegments(m.points, subs);
  for (size_t i = 0; i < subs.size(); ++i) {
    const uint32_t e = edge_of[i], s = joined.segment_of[i];
    m.tri_seg[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = s;
    if (const uint32_t tw = m.twin(e); tw != GDMR_NONE) m.tri_seg[3 * GDMR_EDGE_TRI(tw) + GDMR_EDGE_IDX(tw)] = s;
  }
  m.segments = joined.segments;
  m.vert_kind = std::move(joined.vert_kind);

  Pslg& p = out.pslg;
  p.source = parts.node;
  p.first_index = info.first_index;
  p.points.assign(m.points.begin(), m.points.end());
  p.point_markers = std::move(parts.info.point_markers);
  p.num_point_attrs = info.num_point_attrs;
  if (p.num_point_attrs > 0) p.point_attrs = std::move(parts.info.point_attrs);
  p.segments = std::move(joined.segments);
  p.segment_lines = std::move(joined.lines);
  p.has_segments_section = true;
  keep_holes_outside(m, poly, out);

  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    out.domain_area += 0.5 * area2(m.points[m.v(t, 0)], m.points[m.v(t, 1)], m.points[m.v(t, 2)]);
  out.flips = make_constrained_delaunay(m, parts.ele);
  return out;
}

}  // namespace gdmr
