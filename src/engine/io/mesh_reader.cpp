#include "io/mesh_reader.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "core/adjacency.h"
#include "core/error.h"
#include "core/geometry.h"
#include "io/text_records.h"

namespace gdmr {

Mesh read_triangle_mesh(const std::string& node_path, const std::string& ele_path, TriangleMeshFileInfo* info) {
  TriangleMeshFileInfo local;
  TriangleMeshFileInfo& fi = info ? *info : local;
  fi = TriangleMeshFileInfo{};
  MeshArray<Vec2> points;  // the mesh's own array, moved into it

  // ---- .node ----
  TextRecords node(node_path);
  node.need_next("the .node header");
  const long long nv = node.integer(0, "vertex count");
  const long long dim = node.size() > 1 ? node.integer(1, "dimension") : 2;
  const long long na = node.size() > 2 ? node.integer(2, "attribute count") : 0;
  const long long nb = node.size() > 3 ? node.integer(3, "boundary marker count") : 0;
  if (nv < 0 || nv > 0xFFFFFFF0ll) node.fail("bad vertex count " + std::to_string(nv));
  if (dim != 2) node.fail("dimension must be 2, not " + std::to_string(dim));
  if (na < 0 || na > 1000000) node.fail("bad attribute count " + std::to_string(na));
  if (nb != 0 && nb != 1) node.fail("boundary marker count must be 0 or 1, not " + std::to_string(nb));
  fi.num_point_attrs = static_cast<int>(na);
  points.resize(nv, Vec2{});
  fi.point_markers.assign(nv, 0);
  fi.point_attrs.assign(nv, {});
  for (long long v = 0; v < nv; ++v) {
    node.need_next("a vertex line");
    const long long id = node.integer(0, "vertex index");
    if (v == 0) {
      if (id != 0 && id != 1) node.fail("first vertex must be numbered 0 or 1, not " + std::to_string(id));
      fi.first_index = static_cast<int>(id);
    }
    if (id != v + fi.first_index)
      node.fail("vertex numbered " + std::to_string(id) + ", expected " + std::to_string(v + fi.first_index));
    points[v] = {node.real(1, "x coordinate"), node.real(2, "y coordinate")};
    auto& attrs = fi.point_attrs[v];
    attrs.resize(na);
    for (long long j = 0; j < na; ++j) attrs[j] = node.real(3 + j, "vertex attribute");
    if (nb) fi.point_markers[v] = static_cast<int>(node.integer(3 + na, "boundary marker"));
  }

  // ---- .ele ----
  TextRecords ele(ele_path);
  ele.need_next("the .ele header");
  const long long nt = ele.integer(0, "triangle count");
  const long long corners = ele.size() > 1 ? ele.integer(1, "nodes per triangle") : 3;
  const long long ta = ele.size() > 2 ? ele.integer(2, "attribute count") : 0;
  if (nt < 0 || nt > GDMR_MAX_TRIANGLES) ele.fail("bad triangle count " + std::to_string(nt));
  if (corners != 3 && corners != 6) ele.fail("nodes per triangle must be 3 or 6, not " + std::to_string(corners));
  if (ta < 0 || ta > 1000000) ele.fail("bad attribute count " + std::to_string(ta));
  fi.num_triangle_attrs = static_cast<int>(ta);
  std::vector<uint32_t> tri;
  tri.reserve(3 * size_t(nt));
  for (long long t = 0; t < nt; ++t) {
    ele.need_next("a triangle line");
    const long long id = ele.integer(0, "triangle index");
    if (id != t + fi.first_index)
      ele.fail("triangle numbered " + std::to_string(id) + ", expected " + std::to_string(t + fi.first_index));
    uint32_t c[3];
    for (int i = 0; i < 3; ++i) {
      const long long v = ele.integer(1 + i, "vertex index") - fi.first_index;
      if (v < 0 || v >= nv) ele.fail("vertex " + std::to_string(v + fi.first_index) + " does not exist");
      c[i] = static_cast<uint32_t>(v);
    }
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0]) ele.fail("triangle repeats a vertex");
    tri.insert(tri.end(), {c[0], c[1], c[2]});
    if (ta > 0) fi.triangle_attrs.push_back(ele.real(1 + corners, "triangle attribute"));
  }
  return triangle_mesh(std::move(points), tri, fi.triangle_attrs, ele_path);
}

Mesh triangle_mesh(MeshArray<Vec2> points, const std::vector<uint32_t>& corners, const std::vector<double>& attrs,
                   const std::string& name) {
  Mesh m;
  const size_t nv = points.size(), nt = corners.size() / 3;
  m.points = std::move(points);
  m.vert_kind.assign(nv, GDMR_VERT_FREE);
  m.num_input_vertices = static_cast<uint32_t>(nv);
  m.reserve_triangles(nt);
  std::map<double, uint32_t> region_of;  // attribute value -> region index
  uint64_t clockwise = 0, counterclockwise = 0;
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t* c = &corners[3 * t];
    const double a2 = area2(m.points[c[0]], m.points[c[1]], m.points[c[2]]);
    clockwise += a2 < 0;
    counterclockwise += a2 > 0;
    uint32_t region = GDMR_NONE;
    if (!attrs.empty()) {
      auto [it, fresh] = region_of.try_emplace(attrs[t], static_cast<uint32_t>(m.regions.size()));
      if (fresh) {
        const Vec2 p = (m.points[c[0]] + m.points[c[1]] + m.points[c[2]]) * (1.0 / 3.0);
        m.regions.push_back(Region{p, attrs[t], -1});
      }
      region = it->second;
    }
    m.add_triangle(c[0], c[1], c[2], region);
  }

  // A file written clockwise throughout (a mirrored export) is turned around as a whole. Single inverted
  // triangles are kept as listed: flipping one would break the consistent orientation link_neighbours needs,
  // and the mesh checker is the place to report them.
  if (clockwise > counterclockwise)
    for (uint32_t t = 0; t < m.num_triangles(); ++t) std::swap(m.tri_v[3 * t + 1], m.tri_v[3 * t + 2]);

  try {
    link_neighbours(m);
  } catch (const std::runtime_error& e) {
    throw InputError(name + ": " + e.what());
  }
  return m;
}

}  // namespace gdmr
