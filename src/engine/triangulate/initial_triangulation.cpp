#include "triangulate/initial_triangulation.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <array>
#include <deque>
#include <unordered_map>

#include "core/error.h"
#include "core/geometry.h"

namespace gdmr {
namespace {

enum class Side : uint8_t { kIn, kExterior, kHole };
struct FaceInfo {
  Side side = Side::kIn;
  uint32_t region = GDMR_NONE;
  uint32_t id = GDMR_NONE;
};

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Crossing segments are refused by validation, so any construction-requiring intersection is a bug upstream.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;
using Vh = Cdt::Vertex_handle;
using Fh = Cdt::Face_handle;

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

SourceLine line_of(const std::vector<SourceLine>& lines, size_t i, const std::string& file) {
  if (i < lines.size()) return lines[i];
  return SourceLine{file.empty() ? "<input>" : file, 0};
}

// Floods faces reachable from `seeds` without crossing a constrained edge, applying `mark` to each; `open` says
// whether a face may still be entered.
template <class Open, class Mark>
void flood(const Cdt& cdt, std::vector<Fh> seeds, Open open, Mark mark) {
  std::vector<Fh> stack = std::move(seeds);
  while (!stack.empty()) {
    Fh f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      Fh g = f->neighbor(i);
      if (cdt.is_constrained({f, i}) || !open(g)) continue;
      mark(g);
      stack.push_back(g);
    }
  }
}

// -D: recover every segment in the plain Delaunay triangulation by splitting missing subsegments at their
// midpoints until each is a chain of Delaunay edges. Returns the subsegments (a, b, segment id).
std::vector<std::array<uint32_t, 3>> recover_segments_by_splitting(Cdt& cdt, std::vector<Vh>& vh, Mesh& mesh) {
  std::vector<std::array<uint32_t, 3>> pending, present;
  for (uint32_t s = 0; s < mesh.segments.size(); ++s) pending.push_back({mesh.segments[s].a, mesh.segments[s].b, s});
  const size_t cap = 10'000'000;
  while (!pending.empty()) {
    while (!pending.empty()) {
      auto [a, b, s] = pending.back();
      pending.pop_back();
      if (cdt.is_edge(vh[a], vh[b])) {
        present.push_back({a, b, s});
        continue;
      }
      if (mesh.points.size() > cap) throw LimitError("conforming segment recovery needed more than 10M points");
      const Vec2 m = (mesh.points[a] + mesh.points[b]) * 0.5;
      const uint32_t id = static_cast<uint32_t>(mesh.points.size());
      mesh.points.push_back(m);
      mesh.vert_kind.push_back(s);
      Vh h = cdt.insert(K::Point_2(m.x, m.y));
      h->info() = id;
      vh.push_back(h);
      pending.push_back({a, id, s});
      pending.push_back({id, b, s});
    }
    // A later split can break an earlier-recovered subsegment: re-verify until stable.
    std::vector<std::array<uint32_t, 3>> keep;
    for (auto& e : present) (cdt.is_edge(vh[e[0]], vh[e[1]]) ? keep : pending).push_back(e);
    present.swap(keep);
  }
  return present;
}

// Segment s as the user numbered it (before validation split any).
int64_t segment_number(const Pslg& p, uint32_t s) {
  return int64_t(s < p.segment_origin.size() ? p.segment_origin[s] : s) + p.first_index;
}

// Drops the input segments marked `stray` from the mesh (with a warning each, the first few listed) and returns
// the new id of every input segment (GDMR_NONE for a dropped one); vertices on a dropped segment (-D splits)
// become free, unused vertices.
std::vector<uint32_t> drop_stray(const std::vector<char>& stray, const Pslg& pslg, Mesh& mesh,
                                 InitialTriangulation& out) {
  std::vector<uint32_t> id(mesh.segments.size());
  uint32_t k = 0;
  for (uint32_t s = 0; s < mesh.segments.size(); ++s) {
    if (!stray[s]) {
      mesh.segments[k] = mesh.segments[s];
      id[s] = k++;
      continue;
    }
    id[s] = GDMR_NONE;
    out.dropped_segments.push_back(s);
    if (out.dropped_segments.size() <= 10)
      out.warnings.push_back(where(line_of(pslg.segment_lines, s, pslg.source)) + ": segment " +
                             std::to_string(segment_number(pslg, s)) +
                             " lies outside the domain (in a hole or the exterior): dropped, as Triangle does");
  }
  if (out.dropped_segments.size() > 10)
    out.warnings.push_back(std::to_string(out.dropped_segments.size() - 10) +
                           " more segments outside the domain dropped (not listed)");
  mesh.segments.resize(k);
  for (uint32_t& kind : mesh.vert_kind)
    if (kind < id.size()) kind = id[kind] == GDMR_NONE ? GDMR_VERT_FREE : id[kind];
  return id;
}

}  // namespace

InitialTriangulation triangulate(const Pslg& pslg, const TriangulateOptions& opt) {
  InitialTriangulation out;
  Mesh& mesh = out.mesh;
  mesh.points.assign(pslg.points.begin(), pslg.points.end());
  mesh.num_input_vertices = static_cast<uint32_t>(pslg.points.size());
  mesh.vert_kind.assign(pslg.points.size(), GDMR_VERT_INPUT);
  mesh.segments = pslg.segments;
  mesh.regions = pslg.regions;

  Cdt cdt;
  std::vector<std::pair<K::Point_2, uint32_t>> pts;
  pts.reserve(pslg.points.size());
  for (uint32_t i = 0; i < pslg.points.size(); ++i) pts.emplace_back(K::Point_2(pslg.points[i].x, pslg.points[i].y), i);
  cdt.insert(pts.begin(), pts.end());  // spatially sorted bulk insertion
  std::vector<Vh> vh(pslg.points.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) vh[v->info()] = v;
  for (uint32_t i = 0; i < vh.size(); ++i)
    if (vh[i] == Vh()) vh[i] = cdt.insert(pts[i].first);  // an exact duplicate: share the first vertex
  if (cdt.dimension() < 2) throw InputError(where({pslg.source, 0}) + ": all vertices are collinear: no triangle can be made");

  // Constrained edges, each mapped to its input segment.
  std::unordered_map<uint64_t, uint32_t> seg_of_edge;
  std::vector<std::array<uint32_t, 3>> subsegments;
  if (opt.conforming) {
    subsegments = recover_segments_by_splitting(cdt, vh, mesh);
  } else {
    for (uint32_t s = 0; s < mesh.segments.size(); ++s) subsegments.push_back({mesh.segments[s].a, mesh.segments[s].b, s});
  }
  seg_of_edge.reserve(subsegments.size() * 2);
  try {
    for (auto& [a, b, s] : subsegments) {
      if (vh[a] == vh[b]) continue;  // validation refuses these; never constrain a point to itself
      cdt.insert_constraint(vh[a], vh[b]);
      seg_of_edge[edge_key(vh[a]->info(), vh[b]->info())] = s;
    }
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    throw InputError(where({pslg.source, 0}) + ": segments intersect (validation should have named them)");
  }

  // Exterior (unless -c keeps the convex hull) and holes.
  std::vector<Fh> seeds;
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
    if (!cdt.is_infinite(f)) continue;
    f->info().side = Side::kExterior;
    seeds.push_back(f);
  }
  if (!opt.convex_hull && pslg.has_segments_section)
    flood(cdt, seeds, [](Fh g) { return g->info().side == Side::kIn; }, [](Fh g) { g->info().side = Side::kExterior; });
  for (size_t h = 0; h < pslg.holes.size(); ++h) {
    const SourceLine src = line_of(pslg.hole_lines, h, pslg.source);
    Cdt::Locate_type lt;
    int li;
    Fh f = cdt.locate(K::Point_2(pslg.holes[h].p.x, pslg.holes[h].p.y), lt, li);
    if (lt == Cdt::VERTEX) input_error(src, "hole " + std::to_string(h + 1) + " lies on a vertex");
    if (lt == Cdt::EDGE && cdt.is_constrained({f, li})) input_error(src, "hole " + std::to_string(h + 1) + " lies on a segment");
    if (lt == Cdt::OUTSIDE_CONVEX_HULL || lt == Cdt::OUTSIDE_AFFINE_HULL || f->info().side == Side::kExterior)
      input_error(src, "hole " + std::to_string(h + 1) + " lies outside the domain");
    if (f->info().side == Side::kHole) {
      out.warnings.push_back(where(src) + ": hole " + std::to_string(h + 1) + " lies in a region another hole already removed");
      continue;
    }
    f->info().side = Side::kHole;
    flood(cdt, {f}, [](Fh g) { return g->info().side == Side::kIn; }, [](Fh g) { g->info().side = Side::kHole; });
  }
  for (size_t r = 0; r < pslg.regions.size(); ++r) {
    const SourceLine src = line_of(pslg.region_lines, r, pslg.source);
    Cdt::Locate_type lt;
    int li;
    Fh f = cdt.locate(K::Point_2(pslg.regions[r].p.x, pslg.regions[r].p.y), lt, li);
    if (lt == Cdt::OUTSIDE_CONVEX_HULL || lt == Cdt::OUTSIDE_AFFINE_HULL || f->info().side != Side::kIn) {
      out.warnings.push_back(where(src) + ": region " + std::to_string(r + 1) + " lies outside the domain; ignored");
      continue;
    }
    const uint32_t id = static_cast<uint32_t>(r);
    f->info().region = id;
    flood(cdt, {f}, [&](Fh g) { return g->info().side == Side::kIn && g->info().region != id; },
          [&](Fh g) { g->info().region = id; });
  }

  // Number the remaining faces and convert to the SoA mesh.
  uint32_t n = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().side == Side::kIn) f->info().id = n++;
  if (n == 0) throw InputError(where({pslg.source, 0}) + ": the domain is empty: the boundary and holes leave no triangle");

  // A segment with the exterior or a hole on both sides cannot be part of the mesh: dropped with a warning, as
  // Triangle does (never silently: the user drew it for a reason), or refused when asked to be strict.
  std::vector<char> stray(mesh.segments.size(), 0);
  for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) {
    if (!cdt.is_constrained(*e)) continue;
    const Fh f = e->first, g = f->neighbor(e->second);
    if (f->info().side == Side::kIn || g->info().side == Side::kIn) continue;
    const uint32_t a = f->vertex(Cdt::cw(e->second))->info(), b = f->vertex(Cdt::ccw(e->second))->info();
    const uint32_t sid = seg_of_edge.at(edge_key(a, b));
    const std::string what = "segment " + std::to_string(segment_number(pslg, sid)) +
                             " lies outside the domain (in a hole or the exterior)";
    const SourceLine src = line_of(pslg.segment_lines, sid, pslg.source);
    if (!opt.drop_stray_segments) input_error(src, what + ": it cannot be meshed");
    stray[sid] = 1;
  }
  const std::vector<uint32_t> seg_id = drop_stray(stray, pslg, mesh, out);

  mesh.reserve_triangles(n);
  std::unordered_map<uint64_t, uint32_t> hull_segment;  // boundary edges that are no input segment (-c, or a .node)
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().side != Side::kIn) continue;
    const uint32_t t = mesh.add_triangle(f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info(), f->info().region);
    out.domain_area += 0.5 * area2(mesh.points[mesh.v(t, 0)], mesh.points[mesh.v(t, 1)], mesh.points[mesh.v(t, 2)]);
    for (int i = 0; i < 3; ++i) {
      // Our edge i runs v[i] -> v[i+1]; CGAL indexes an edge by its opposite vertex, (i+2)%3.
      const int ci = (i + 2) % 3;
      const uint32_t a = f->vertex(i)->info(), b = f->vertex((i + 1) % 3)->info();
      Fh g = f->neighbor(ci);
      if (g->info().side == Side::kIn && !cdt.is_infinite(g)) {
        const int gj = cdt.mirror_index(f, ci);
        mesh.tri_n[3 * t + i] = GDMR_EDGE_REF(g->info().id, static_cast<uint32_t>((gj + 1) % 3));
      }
      if (cdt.is_constrained({f, ci})) {
        mesh.tri_seg[3 * t + i] = seg_id[seg_of_edge.at(edge_key(a, b))];
      } else if (mesh.tri_n[3 * t + i] == GDMR_NONE) {
        auto [it, fresh] = hull_segment.try_emplace(edge_key(a, b), static_cast<uint32_t>(mesh.segments.size()));
        if (fresh) mesh.segments.push_back(Segment{a, b, 1});
        mesh.tri_seg[3 * t + i] = it->second;
      }
    }
  }
  return out;
}

}  // namespace gdmr

namespace gdmr {

void drop_segments(Pslg& pslg, const std::vector<uint32_t>& ids) {
  if (ids.empty()) return;
  std::vector<char> drop(pslg.segments.size(), 0);
  for (uint32_t s : ids) drop[s] = 1;
  const bool lines = pslg.segment_lines.size() == pslg.segments.size();
  const bool origin = pslg.segment_origin.size() == pslg.segments.size();
  size_t k = 0;
  for (size_t s = 0; s < pslg.segments.size(); ++s) {
    if (drop[s]) continue;
    pslg.segments[k] = pslg.segments[s];
    if (lines) pslg.segment_lines[k] = pslg.segment_lines[s];
    if (origin) pslg.segment_origin[k] = pslg.segment_origin[s];
    ++k;
  }
  pslg.segments.resize(k);
  if (lines) pslg.segment_lines.resize(k);
  if (origin) pslg.segment_origin.resize(k);
}

}  // namespace gdmr
