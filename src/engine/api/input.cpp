#include "api/input.h"

#include <limits>

#include "core/error.h"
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

Pslg read_input(const std::string& path) { return read_pslg(path); }

}  // namespace gdmr
