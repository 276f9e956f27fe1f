#include "io/msh_writer.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <map>
#include <vector>

#include "io/boundary_markers.h"
#include "io/triangle_writer.h"

namespace gdmr {
namespace {

struct Box {
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  void add(Vec2 p) {
    lo[0] = std::min(lo[0], p.x), lo[1] = std::min(lo[1], p.y);
    hi[0] = std::max(hi[0], p.x), hi[1] = std::max(hi[1], p.y);
  }
};

// One physical group and the entity that carries it: its lines (edge references) or triangles.
struct Group {
  int tag = 0;
  std::string name;
  std::vector<uint32_t> items;
  Box box;
};

std::string number_text(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// Each subsegment once: from the side without a twin (boundary) or from the smaller edge reference.
bool subsegment_once(const Mesh& m, uint32_t e) {
  if (m.seg(e) == GDMR_NONE) return false;
  const uint32_t tw = m.twin(e);
  return tw == GDMR_NONE || e < tw;
}

std::vector<Group> line_groups(const Mesh& m) {
  std::map<int, std::vector<uint32_t>> by_marker;
  for (uint32_t e = 0; e < 4 * m.num_triangles(); ++e)
    if ((e & 3) != 3 && subsegment_once(m, e)) by_marker[edge_marker(m, e)].push_back(e);
  int next_tag = 1;
  for (const auto& [marker, _] : by_marker) next_tag = std::max(next_tag, marker + 1);
  std::vector<Group> groups;
  for (auto& [marker, edges] : by_marker) {
    Group g;
    g.tag = marker > 0 ? marker : next_tag++;
    g.name = "marker_" + std::to_string(marker);
    g.items = std::move(edges);
    for (uint32_t e : g.items) g.box.add(m.points[m.org(e)]), g.box.add(m.points[m.dst(e)]);
    groups.push_back(std::move(g));
  }
  return groups;
}

std::vector<Group> triangle_groups(const Mesh& m) {
  std::map<double, std::vector<uint32_t>> by_attribute;
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    const uint32_t r = m.tri_region[t];
    by_attribute[r < m.regions.size() ? m.regions[r].attribute : 0.0].push_back(t);
  }
  std::vector<Group> groups;
  for (auto& [attribute, tris] : by_attribute) {
    Group g;
    g.tag = static_cast<int>(groups.size()) + 1;
    g.name = m.regions.empty() ? "domain" : "attribute_" + number_text(attribute);
    g.items = std::move(tris);
    for (uint32_t t : g.items)
      for (int i = 0; i < 3; ++i) g.box.add(m.points[m.v(t, i)]);
    groups.push_back(std::move(g));
  }
  return groups;
}

void physical_names(TextFile& f, const std::vector<Group>& lines, const std::vector<Group>& tris) {
  f.put("$PhysicalNames\n").num(lines.size() + tris.size()).put('\n');
  for (const Group& g : lines) f.put("1 ").num(g.tag).put(" \"").put(g.name).put("\"\n");
  for (const Group& g : tris) f.put("2 ").num(g.tag).put(" \"").put(g.name).put("\"\n");
  f.put("$EndPhysicalNames\n");
}

void coordinates(TextFile& f, Vec2 p) { f.num(p.x).put(' ').num(p.y).put(" 0"); }

void entity_box(TextFile& f, const Box& b) {
  f.num(b.lo[0]).put(' ').num(b.lo[1]).put(" 0 ").num(b.hi[0]).put(' ').num(b.hi[1]).put(" 0");
}

// -o2: a line is gmsh type 8 (ends, then the midpoint), a triangle type 9 (corners, then the midpoints of edges
// 01, 12, 20); otherwise types 1 and 2.
void line_nodes(TextFile& f, const Mesh& m, const SecondOrderNodes* so, uint32_t e) {
  f.put(' ').num(uint64_t(m.org(e)) + 1).put(' ').num(uint64_t(m.dst(e)) + 1);
  if (so) f.put(' ').num(uint64_t(so->on_edge(GDMR_EDGE_TRI(e), GDMR_EDGE_IDX(e))) + 1);
  f.put('\n');
}

void triangle_nodes(TextFile& f, const Mesh& m, const SecondOrderNodes* so, uint32_t t) {
  for (int k = 0; k < 3; ++k) f.put(' ').num(uint64_t(m.v(t, k)) + 1);
  if (so)
    for (uint32_t i = 0; i < 3; ++i) f.put(' ').num(uint64_t(so->on_edge(t, i)) + 1);
  f.put('\n');
}

Vec2 node_point(const Mesh& m, const SecondOrderNodes* so, uint64_t v) {
  return v < m.num_vertices() ? m.points[v] : so->points[v - m.num_vertices()];
}

void write_41(TextFile& f, const Mesh& m, const SecondOrderNodes* so, const std::vector<Group>& lines,
              const std::vector<Group>& tris) {
  f.put("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  physical_names(f, lines, tris);
  // Entities: no points, one curve per 1D group, one surface per 2D group, each with its one physical tag and
  // no bounding entities (a mesh-only, "discrete" model).
  f.put("$Entities\n0 ").num(lines.size()).put(' ').num(tris.size()).put(" 0\n");
  for (size_t i = 0; i < lines.size(); ++i) {
    f.num(i + 1).put(' ');
    entity_box(f, lines[i].box);
    f.put(" 1 ").num(lines[i].tag).put(" 0\n");
  }
  for (size_t i = 0; i < tris.size(); ++i) {
    f.num(i + 1).put(' ');
    entity_box(f, tris[i].box);
    f.put(" 1 ").num(tris[i].tag).put(" 0\n");
  }
  f.put("$EndEntities\n");

  const uint64_t nv = m.num_vertices() + (so ? so->points.size() : 0);
  f.put("$Nodes\n1 ").num(nv).put(" 1 ").num(nv).put('\n');
  f.put("2 1 0 ").num(nv).put('\n');
  for (uint64_t v = 0; v < nv; ++v) f.num(v + 1).put('\n');
  for (uint64_t v = 0; v < nv; ++v) coordinates(f, node_point(m, so, v)), f.put('\n');
  f.put("$EndNodes\n");

  uint64_t nlines = 0;
  for (const Group& g : lines) nlines += g.items.size();
  const uint64_t total = nlines + m.num_triangles();
  f.put("$Elements\n").num(lines.size() + tris.size()).put(' ').num(total).put(" 1 ").num(total).put('\n');
  uint64_t tag = 1;
  for (size_t i = 0; i < lines.size(); ++i) {
    f.put("1 ").num(i + 1).put(so ? " 8 " : " 1 ").num(lines[i].items.size()).put('\n');
    for (uint32_t e : lines[i].items) {
      f.num(tag++);
      line_nodes(f, m, so, e);
    }
  }
  for (size_t i = 0; i < tris.size(); ++i) {
    f.put("2 ").num(i + 1).put(so ? " 9 " : " 2 ").num(tris[i].items.size()).put('\n');
    for (uint32_t t : tris[i].items) {
      f.num(tag++);
      triangle_nodes(f, m, so, t);
    }
  }
  f.put("$EndElements\n");
}

void write_22(TextFile& f, const Mesh& m, const SecondOrderNodes* so, const std::vector<Group>& lines,
              const std::vector<Group>& tris) {
  f.put("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n");
  physical_names(f, lines, tris);
  const uint64_t nv = m.num_vertices() + (so ? so->points.size() : 0);
  f.put("$Nodes\n").num(nv).put('\n');
  for (uint64_t v = 0; v < nv; ++v) {
    f.num(v + 1).put(' ');
    coordinates(f, node_point(m, so, v));
    f.put('\n');
  }
  f.put("$EndNodes\n");
  uint64_t nlines = 0;
  for (const Group& g : lines) nlines += g.items.size();
  f.put("$Elements\n").num(nlines + m.num_triangles()).put('\n');
  uint64_t tag = 1;
  // Each element: tag, type, 2 tags (physical group, elementary entity), nodes.
  for (size_t i = 0; i < lines.size(); ++i)
    for (uint32_t e : lines[i].items) {
      f.num(tag++).put(so ? " 8 2 " : " 1 2 ").num(lines[i].tag).put(' ').num(i + 1);
      line_nodes(f, m, so, e);
    }
  for (size_t i = 0; i < tris.size(); ++i)
    for (uint32_t t : tris[i].items) {
      f.num(tag++).put(so ? " 9 2 " : " 2 2 ").num(tris[i].tag).put(' ').num(i + 1);
      triangle_nodes(f, m, so, t);
    }
  f.put("$EndElements\n");
}

}  // namespace

void write_msh(const std::string& path, const Mesh& m, MshVersion version, const SecondOrderNodes* so) {
  const std::vector<Group> lines = line_groups(m), tris = triangle_groups(m);
  TextFile f(path);
  if (version == MshVersion::k41)
    write_41(f, m, so, lines, tris);
  else
    write_22(f, m, so, lines, tris);
  f.close();
}

}  // namespace gdmr
