#include "api/input.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "io/mesh_reader.h"
#include "io/poly_reader.h"

namespace gdmr {

namespace {

// In-memory input has no file and line: messages start with "<input>", as validate_pslg's do.
[[noreturn]] void bad_array(const std::string& msg) { input_error(SourceLine{}, msg); }

void require_multiple(std::span<const double> a, size_t k, const char* name, const char* layout) {
  if (a.size() % k != 0)
    bad_array(std::string(name) + " has " + std::to_string(a.size()) + " numbers, not a multiple of " +
              std::to_string(k) + " (" + layout + ")");
}

template <class T>
void require_one_each(std::span<const T> a, size_t n, const char* name, const char* what) {
  if (!a.empty() && a.size() != n)
    bad_array(std::string(name) + " has " + std::to_string(a.size()) + " entries for " + std::to_string(n) + " " +
              what);
}

uint32_t vertex_id(int64_t id, size_t segment) {
  if (id < 0 || id >= static_cast<int64_t>(std::numeric_limits<uint32_t>::max()))
    bad_array("segment " + std::to_string(segment) + " has endpoint " + std::to_string(id) +
              ", which is no vertex id (ids count from 0)");
  return static_cast<uint32_t>(id);
}

}  // namespace

Pslg pslg_from_arrays(const PslgArrays& a) {
  require_multiple(a.vertices, 2, "vertices", "x, y per vertex");
  if (a.segments.size() % 2 != 0)
    bad_array("segments has " + std::to_string(a.segments.size()) + " ids, not a multiple of 2 (a, b per segment)");
  require_multiple(a.holes, 2, "holes", "x, y per hole");
  require_multiple(a.regions, 4, "regions", "x, y, attribute, max_area per region");
  const size_t n = a.vertices.size() / 2, ns = a.segments.size() / 2;
  require_one_each(a.vertex_markers, n, "vertex_markers", "vertices");
  require_one_each(a.segment_markers, ns, "segment_markers", "segments");

  const int na = a.vertex_attributes.empty() ? 0 : a.num_vertex_attributes;
  if (na < 0 || (na == 0 && !a.vertex_attributes.empty()) || a.vertex_attributes.size() != n * size_t(na))
    bad_array("vertex_attributes has " + std::to_string(a.vertex_attributes.size()) + " numbers for " +
              std::to_string(n) + " vertices with " + std::to_string(a.num_vertex_attributes) + " attributes each");

  Pslg p;
  p.first_index = 0;
  p.num_point_attrs = na;
  if (na > 0) {
    p.point_attrs.resize(n);
    for (size_t i = 0; i < n; ++i)
      p.point_attrs[i].assign(a.vertex_attributes.begin() + i * na, a.vertex_attributes.begin() + (i + 1) * na);
  }  // messages name items by their 0-based index
  p.has_segments_section = ns > 0;
  p.points.resize(n);
  p.point_markers.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    p.points[i] = {a.vertices[2 * i], a.vertices[2 * i + 1]};
    if (!a.vertex_markers.empty()) p.point_markers[i] = a.vertex_markers[i];
  }
  p.segments.resize(ns);
  for (size_t s = 0; s < ns; ++s) {
    p.segments[s].a = vertex_id(a.segments[2 * s], s);
    p.segments[s].b = vertex_id(a.segments[2 * s + 1], s);
    p.segments[s].marker = a.segment_markers.empty() ? 0 : a.segment_markers[s];
  }
  for (size_t h = 0; h + 1 < a.holes.size(); h += 2) p.holes.push_back(Hole{{a.holes[h], a.holes[h + 1]}});
  for (size_t r = 0; r + 3 < a.regions.size(); r += 4)
    p.regions.push_back(Region{{a.regions[r], a.regions[r + 1]}, a.regions[r + 2], a.regions[r + 3]});
  return p;
}

ExistingMeshParts existing_mesh_from_arrays(const ExistingMeshArrays& a) {
  Pslg p = pslg_from_arrays(a.pslg);
  const size_t n = p.points.size();
  for (size_t v = 0; v < n; ++v)
    if (!std::isfinite(p.points[v].x) || !std::isfinite(p.points[v].y))
      bad_array("vertex " + std::to_string(v) + " has a coordinate that is not a finite number");
  // Validation (validate_pslg) does not run on a mesh, so the segment ends are checked here.
  for (size_t s = 0; s < p.segments.size(); ++s)
    for (uint32_t v : {p.segments[s].a, p.segments[s].b})
      if (v >= n)
        bad_array("segment " + std::to_string(s) + " has endpoint " + std::to_string(v) + ", which is no vertex id (" +
                  std::to_string(n) + " vertices, ids count from 0)");

  if (a.triangles.size() % 3 != 0)
    bad_array("triangles has " + std::to_string(a.triangles.size()) +
              " ids, not a multiple of 3 (a, b, c per triangle)");
  const size_t nt = a.triangles.size() / 3;
  if (nt == 0) bad_array("triangles is empty: refining a mesh needs at least one triangle");
  if (nt > GDMR_MAX_TRIANGLES) bad_array(std::to_string(nt) + " triangles are more than gdmr can hold");
  require_one_each(a.triangle_attributes, nt, "triangle_attributes", "triangles");
  require_one_each(a.triangle_max_area, nt, "triangle_max_area", "triangles");
  std::vector<uint32_t> corners(3 * nt);
  for (size_t t = 0; t < nt; ++t) {
    for (int i = 0; i < 3; ++i) {
      const int64_t v = a.triangles[3 * t + i];
      if (v < 0 || v >= static_cast<int64_t>(n))
        bad_array("triangle " + std::to_string(t) + " has vertex " + std::to_string(v) + ", which is no vertex id (" +
                  std::to_string(n) + " vertices, ids count from 0)");
      corners[3 * t + i] = static_cast<uint32_t>(v);
    }
    const uint32_t* c = &corners[3 * t];
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0])
      bad_array("triangle " + std::to_string(t) + " (vertices " + std::to_string(c[0]) + ", " + std::to_string(c[1]) +
                ", " + std::to_string(c[2]) + ") repeats a vertex");
  }

  ExistingMeshParts parts;
  parts.area.reserve(a.triangle_max_area.size());
  for (size_t t = 0; t < a.triangle_max_area.size(); ++t) {
    const double bound = a.triangle_max_area[t];
    if (std::isnan(bound)) bad_array("triangle_max_area of triangle " + std::to_string(t) + " is not a number");
    parts.area.push_back(bound > 0 ? bound : -1);  // as an .area file: <= 0 leaves the triangle unbounded
  }
  TriangleMeshFileInfo& info = parts.info;
  info.first_index = 0;
  info.num_point_attrs = p.num_point_attrs;
  info.point_attrs = p.num_point_attrs > 0 ? std::move(p.point_attrs) : std::vector<std::vector<double>>(n);
  info.point_markers = p.point_markers;
  info.num_triangle_attrs = a.triangle_attributes.empty() ? 0 : 1;
  info.triangle_attrs.assign(a.triangle_attributes.begin(), a.triangle_attributes.end());
  parts.mesh = triangle_mesh(MeshArray<Vec2>(p.points.begin(), p.points.end()), corners, info.triangle_attrs, "<input>");
  // Segments or holes play the .poly's part (its vertices are the mesh's: the same array).
  parts.has_poly = !p.segments.empty() || !p.holes.empty();
  if (parts.has_poly) {
    p.point_attrs.clear();
    p.regions.clear();
    parts.poly = std::move(p);
  }
  return parts;
}

Pslg read_input(const std::string& path) { return read_pslg(path); }

}  // namespace gdmr
