#include "cgal_mesher.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <unordered_map>
#include <vector>

#include "bench_common.h"

namespace gdmr::bench {
namespace {

// The configuration of CGAL's own Mesh_2 examples: exact predicates, double coordinates.
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// validate_pslg refuses crossing segments, so constraints never need intersection constructions.
using Cdt =
    CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
using Mesher = CGAL::Delaunay_mesher_2<Cdt, Criteria>;

// Between clock reads the mesher inserts this many points: cheap enough to be invisible in the timing, small
// enough to stop within milliseconds of the limit.
constexpr int kStepsPerCheck = 4096;

Mesh to_gdmr_mesh(const Cdt& cdt) {
  Mesh m;
  std::unordered_map<Cdt::Vertex_handle, uint32_t> id;
  id.reserve(cdt.number_of_vertices());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    id.emplace(v, m.num_vertices());
    m.points.push_back({v->point().x(), v->point().y()});
  }
  m.vert_kind.assign(m.points.size(), GDMR_VERT_FREE);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    // CGAL's faces are counter-clockwise, as gdmr's.
    for (int i = 0; i < 3; ++i) m.tri_v.push_back(id.at(f->vertex(i)));
  }
  const size_t n = m.tri_v.size();
  m.tri_n.assign(n, GDMR_NONE);  // adjacency is not needed by quality_stats
  m.tri_seg.assign(n, GDMR_NONE);
  m.tri_region.assign(n / 3, GDMR_NONE);
  return m;
}

}  // namespace

double cgal_shape_bound(double min_angle_deg) {
  const double s = std::sin(min_angle_deg * M_PI / 180.0);
  return s * s;
}

double equilateral_edge(double area) { return area > 0 ? std::sqrt(4.0 * area / std::sqrt(3.0)) : 0.0; }

CgalMeshResult cgal_mesh(const Pslg& pslg, const CgalMeshOptions& opt) {
  CgalMeshResult r;
  Cdt cdt;
  Stopwatch t0;
  std::vector<Cdt::Vertex_handle> vh;
  vh.reserve(pslg.points.size());
  for (const Vec2& p : pslg.points) vh.push_back(cdt.insert(Cdt::Point(p.x, p.y)));
  for (const Segment& s : pslg.segments) cdt.insert_constraint(vh[s.a], vh[s.b]);
  r.seconds_insert = t0.wall();
  r.cpu_insert = t0.cpu();

  Stopwatch t1;
  std::vector<Cdt::Point> seeds;
  for (const Hole& h : pslg.holes) seeds.emplace_back(h.p.x, h.p.y);
  Mesher mesher(cdt, Criteria(cgal_shape_bound(opt.min_angle_deg), opt.max_edge));
  mesher.set_seeds(seeds.begin(), seeds.end(), /*mark=*/false);
  // init() + step_by_step_refine_mesh() is refine_mesh()'s own loop cut into slices, so a non-terminating run
  // (angle bounds above CGAL's guarantee) can be stopped.
  mesher.init();
  r.status = "done";
  for (;;) {
    bool more = true;
    for (int i = 0; i < kStepsPerCheck && more; ++i) more = mesher.step_by_step_refine_mesh();
    if (!more) break;
    if (opt.time_limit_s > 0 && t1.cpu() > opt.time_limit_s) {
      r.finished = false;
      r.status = "time limit";
      break;
    }
    if (opt.max_vertices > 0 && cdt.number_of_vertices() > opt.max_vertices) {
      r.finished = false;
      r.status = "vertex cap";
      break;
    }
  }
  r.seconds_mesh = t1.wall();
  r.cpu_mesh = t1.cpu();

  r.mesh = to_gdmr_mesh(cdt);
  r.triangles = r.mesh.num_triangles();
  r.vertices = cdt.number_of_vertices();
  return r;
}

}  // namespace gdmr::bench
