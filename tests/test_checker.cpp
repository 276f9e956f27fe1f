// The mesh checker on meshes built by hand: a structured grid whose boundary is the four
// segments of a square, a wedge with a small input angle, and the Delaunay triangulation of random points. Each
// planted defect must be reported with a message that names it.
#include <gtest/gtest.h>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "check/checker.h"
#include "core/adjacency.h"
#include "checker_fixtures.h"

namespace gdmr {
namespace {

using namespace checker_fixtures;

TEST(Checker, AcceptsGrid) {
  Grid g = make_grid(5);
  const CheckReport r = check_mesh(g.mesh, full_options(g));
  EXPECT_TRUE(r.ok) << r.summary();
  EXPECT_EQ(r.num_errors, 0u);
  EXPECT_NEAR(r.min_angle_deg, 45, 1e-9);
  EXPECT_NEAR(r.max_angle_deg, 90, 1e-9);
  EXPECT_NEAR(r.area, 25, 1e-12);
  EXPECT_NEAR(r.max_radius_edge, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(r.mean_quality, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(r.min_area, 0.5);
  EXPECT_EQ(r.max_area_found, 0.5);
}

TEST(Checker, AcceptsDelaunayOfRandomPoints) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Mesh m;
  Dt dt;
  for (uint32_t k = 0; k < 2000; ++k) {
    const Vec2 p{u(rng), u(rng)};
    m.points.push_back(p);
    m.vert_kind.push_back(GDMR_VERT_INPUT);
    dt.insert(K::Point_2(p.x, p.y))->info() = k;
  }
  m.num_input_vertices = m.num_vertices();
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    m.add_triangle(f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info(), GDMR_NONE);
  link_neighbours(m);
  CheckOptions o;
  o.boundary_must_be_segment = false;  // convex hull of a bare point set
  o.conforming = true;
  const CheckReport r = check_mesh(m, o);
  EXPECT_TRUE(r.ok) << r.summary();
  // The strict rule matters: requiring segment boundaries reports the hull.
  CheckOptions strict;
  EXPECT_TRUE(has_error(check_mesh(m, strict), {"boundary edge", "lies on no segment"}));
}

TEST(Checker, InteriorSegmentAlongDiagonalIsCovered) {
  const int n = 4;
  Grid g = make_grid(n);
  Mesh& m = g.mesh;
  // Segment 4 runs corner 0 -> corner 2 along the grid's diagonal edges.
  m.segments.push_back({0, 2, 2});
  g.pslg.segments.push_back({0, 2, 2});
  CheckOptions o = full_options(g);
  EXPECT_TRUE(has_error(check_mesh(m, o), {"segment 4 (0 -> 2) is not covered", "no mesh edge"}));

  for (int k = 0; k < n; ++k) {
    const uint32_t e = find_edge(m, g.lower(k, k), g.id(k + 1, k + 1), g.id(k, k));
    m.tri_seg[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = 4;
    const uint32_t t = m.twin(e);
    m.tri_seg[3 * GDMR_EDGE_TRI(t) + GDMR_EDGE_IDX(t)] = 4;
    if (k > 0) m.vert_kind[g.id(k, k)] = 4;
  }
  const CheckReport r = check_mesh(m, o);
  EXPECT_TRUE(r.ok) << r.summary();
}

// ---------------------------------------------------------------------------------------------------------------
// check_mesh: planted defects

TEST(Checker, ReportsClockwiseTriangle) {
  Grid g = make_grid(3);
  Mesh& m = g.mesh;
  const uint32_t t = g.upper(1, 1);
  std::swap(m.tri_v[3 * t + 1], m.tri_v[3 * t + 2]);
  const CheckReport r = check_mesh(m, full_options(g));
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(has_error(r, {tri_prefix(m, t), "clockwise"})) << r.summary();
}

TEST(Checker, ReportsDegenerateTriangle) {
  Grid g = make_grid(2);
  Mesh& m = g.mesh;
  // Move the centre vertex onto the middle of the bottom edge of triangle 0: (0,0), (1,0), centre collinear.
  m.points[g.id(1, 1)] = {0.5, 0};
  const CheckReport r = check_mesh(m, CheckOptions{});
  EXPECT_TRUE(has_error(r, {tri_prefix(m, g.lower(0, 0)), "degenerate"})) << r.summary();
  // A repeated vertex is degenerate too.
  Grid h = make_grid(2);
  h.mesh.tri_v[3 * h.lower(1, 1) + 2] = h.mesh.tri_v[3 * h.lower(1, 1)];
  EXPECT_TRUE(has_error(check_mesh(h.mesh, CheckOptions{}), {"degenerate", "repeated"}));
}

TEST(Checker, ReportsVertexIdOutOfRange) {
  Grid g = make_grid(2);
  g.mesh.tri_v[3 * g.upper(0, 1) + 1] = 1000;
  const CheckReport r = check_mesh(g.mesh, full_options(g));
  EXPECT_TRUE(has_error(r, {"triangle " + std::to_string(g.upper(0, 1)), "vertex id out of range"})) << r.summary();
}

TEST(Checker, ReportsBrokenNeighbourReference) {
  Grid g = make_grid(3);
  Mesh& m = g.mesh;
  const uint32_t e = find_edge(m, g.lower(1, 1), g.id(2, 2), g.id(1, 1));
  m.tri_n[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = GDMR_EDGE_REF(m.num_triangles() + 5, 0);
  CheckReport r = check_mesh(m, CheckOptions{});
  EXPECT_TRUE(has_error(r, {"edge " + std::to_string(GDMR_EDGE_IDX(e)) + " of triangle " +
                                std::to_string(GDMR_EDGE_TRI(e)),
                            "names no edge"}))
      << r.summary();
  m.tri_n[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = GDMR_EDGE_REF(0, 3);  // edge index 3 does not exist
  r = check_mesh(m, CheckOptions{});
  EXPECT_TRUE(has_error(r, {"names no edge"})) << r.summary();
}

TEST(Checker, ReportsAsymmetricNeighbour) {
  Grid g = make_grid(3);
  Mesh& m = g.mesh;
  const uint32_t e = find_edge(m, g.lower(1, 1), g.id(2, 2), g.id(1, 1));
  const uint32_t other = find_edge(m, g.lower(0, 0), g.id(1, 1), g.id(0, 0));  // linked elsewhere
  m.tri_n[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = m.twin(other);
  const CheckReport r = check_mesh(m, CheckOptions{});
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(has_error(r, {"of triangle " + std::to_string(g.lower(1, 1)), "not symmetric"})) << r.summary();
}

TEST(Checker, ReportsSymmetricLinkBetweenDifferentEdges) {
  Grid g = make_grid(3);
  Mesh& m = g.mesh;
  // Cross-link two diagonals: each pair is symmetric, but the twins join other vertices.
  const uint32_t e1 = find_edge(m, g.lower(0, 0), g.id(1, 1), g.id(0, 0));
  const uint32_t e2 = find_edge(m, g.lower(2, 2), g.id(3, 3), g.id(2, 2));
  const uint32_t n1 = m.twin(e1), n2 = m.twin(e2);
  auto set = [&](uint32_t a, uint32_t b) { m.tri_n[3 * GDMR_EDGE_TRI(a) + GDMR_EDGE_IDX(a)] = b; };
  set(e1, n2);
  set(n2, e1);
  set(e2, n1);
  set(n1, e2);
  const CheckReport r = check_mesh(m, CheckOptions{});
  EXPECT_TRUE(has_error(r, {"does not join the same two vertices"})) << r.summary();
}

TEST(Checker, ReportsUnmarkedBoundaryEdgeAndUncoveredSegment) {
  Grid g = make_grid(3);
  Mesh& m = g.mesh;
  // Unmark the bottom edge (1,0) -> (2,0) of segment 0.
  const uint32_t e = find_edge(m, g.lower(1, 0), g.id(1, 0), g.id(2, 0));
  m.tri_seg[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = GDMR_NONE;
  CheckReport r = check_mesh(m, full_options(g));
  EXPECT_TRUE(has_error(r, {"edge", "of triangle " + std::to_string(g.lower(1, 0)), "lies on no segment"}))
      << r.summary();
  EXPECT_TRUE(has_error(r, {"segment 0 (0 -> 1) is not covered", "after vertex " + std::to_string(g.id(1, 0))}))
      << r.summary();
  // Without the boundary rule the coverage test still catches it.
  CheckOptions o = full_options(g);
  o.boundary_must_be_segment = false;
  r = check_mesh(m, o);
  EXPECT_EQ(r.num_errors, 1u) << r.summary();
  EXPECT_TRUE(has_error(r, {"segment 0", "not covered"}));
}

TEST(Checker, ReportsSegmentChainEndingShort) {
  Grid g = make_grid(3);
  Mesh& m = g.mesh;
  // Segment 3 runs (0,3) -> (0,0); unmark its last piece (0,1) -> (0,0).
  const uint32_t last = find_edge(m, g.upper(0, 0), g.id(0, 1), g.id(0, 0));
  m.tri_seg[3 * GDMR_EDGE_TRI(last) + GDMR_EDGE_IDX(last)] = GDMR_NONE;
  CheckOptions o = full_options(g);
  o.boundary_must_be_segment = false;
  const CheckReport r = check_mesh(m, o);
  EXPECT_TRUE(has_error(r, {"segment 3 (3 -> 0) is not covered", "ends at vertex " + std::to_string(g.id(0, 1))}))
      << r.summary();
}

TEST(Checker, ReportsOneSidedSegmentMark) {
  Grid g = make_grid(3);
  Mesh& m = g.mesh;
  m.segments.push_back({0, 2, 2});  // the diagonal, marked on one side of one edge only
  const uint32_t e = find_edge(m, g.lower(1, 1), g.id(2, 2), g.id(1, 1));
  m.tri_seg[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = 4;
  const CheckReport r = check_mesh(m, CheckOptions{});
  EXPECT_TRUE(has_error(r, {"tri_seg differs across the edge", "4 here, none in twin"})) << r.summary();
}

TEST(Checker, ReportsMarkedEdgeOffItsSegment) {
  Grid g = make_grid(3);
  Mesh& m = g.mesh;
  const uint32_t e = find_edge(m, g.lower(1, 1), g.id(2, 2), g.id(1, 1));
  m.tri_seg[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = 0;
  m.tri_seg[3 * GDMR_EDGE_TRI(m.twin(e)) + GDMR_EDGE_IDX(m.twin(e))] = 0;
  const CheckReport r = check_mesh(m, full_options(g));
  EXPECT_TRUE(has_error(r, {"marked as segment 0 (0 -> 1)", "is not on it"})) << r.summary();
  // The chain of segment 0 now has a stray piece too.
  EXPECT_TRUE(has_error(r, {"segment 0 (0 -> 1)"}));
}

TEST(Checker, ReportsPslgSegmentMissingFromTable) {
  Grid g = make_grid(2);
  g.pslg.segments.push_back({1, 3, 5});
  const CheckReport r = check_mesh(g.mesh, full_options(g));
  EXPECT_TRUE(has_error(r, {"pslg segment 4 (1 -> 3) is missing"})) << r.summary();
}

TEST(Checker, ReportsVertexKindOffItsSegment) {
  Grid g = make_grid(3);
  g.mesh.vert_kind[g.id(1, 1)] = 2;
  g.mesh.vert_kind[g.id(2, 1)] = 77;
  const CheckReport r = check_mesh(g.mesh, full_options(g));
  EXPECT_TRUE(has_error(r, {"vertex " + std::to_string(g.id(1, 1)), "vert_kind says segment 2", "not on it"}))
      << r.summary();
  EXPECT_TRUE(has_error(r, {"vertex " + std::to_string(g.id(2, 1)), "vert_kind 77 is not a segment id"}));
}

TEST(Checker, ReportsNonDelaunayEdge) {
  Grid g = make_grid(2);
  Mesh& m = g.mesh;
  // Pushing the centre out along the diagonal makes the angles opposite the diagonal sum past 180 degrees.
  m.points[g.id(1, 1)] = {1.1, 1.1};
  CheckOptions o;
  o.pslg = &g.pslg;
  CheckReport r = check_mesh(m, o);
  EXPECT_TRUE(has_error(r, {"not locally Delaunay", "vertex " + std::to_string(g.id(0, 1))})) << r.summary();
  o.delaunay = false;
  r = check_mesh(m, o);
  EXPECT_TRUE(r.ok) << r.summary();
}

TEST(Checker, ConformingModeChecksSegmentEdges) {
  const int n = 2;
  Grid g = make_grid(n);
  Mesh& m = g.mesh;
  m.segments.push_back({0, 2, 2});
  g.pslg.segments.push_back({0, 2, 2});
  for (int k = 0; k < n; ++k) {
    const uint32_t e = find_edge(m, g.lower(k, k), g.id(k + 1, k + 1), g.id(k, k));
    m.tri_seg[3 * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e)] = 4;
    m.tri_seg[3 * GDMR_EDGE_TRI(m.twin(e)) + GDMR_EDGE_IDX(m.twin(e))] = 4;
  }
  m.vert_kind[g.id(1, 1)] = 4;
  // Slide the centre along the diagonal segment so the lower diagonal piece is non-Delaunay but constrained.
  m.points[g.id(1, 1)] = {1.1, 1.1};
  CheckOptions o;
  o.pslg = &g.pslg;
  CheckReport r = check_mesh(m, o);
  EXPECT_FALSE(has_error(r, {"on segment 4"})) << r.summary();
  o.conforming = true;
  r = check_mesh(m, o);
  EXPECT_TRUE(has_error(r, {"not locally Delaunay", "on segment 4"})) << r.summary();
}

TEST(Checker, ReportsTriangleInHole) {
  Grid g = make_grid(2);
  g.pslg.holes.push_back({{0.75, 0.25}});  // strictly inside triangle 0
  const CheckReport r = check_mesh(g.mesh, full_options(g));
  EXPECT_EQ(r.num_errors, 1u) << r.summary();
  EXPECT_TRUE(has_error(r, {tri_prefix(g.mesh, g.lower(0, 0)), "lies in a hole", "hole point 0"}));
  // On an unconstrained edge the point is in both triangles beside it.
  g.pslg.holes[0].p = {1.5, 1.5};
  EXPECT_EQ(check_mesh(g.mesh, full_options(g)).num_errors, 2u);
  // Outside the mesh it is harmless.
  g.pslg.holes[0].p = {3, 0.5};
  EXPECT_TRUE(check_mesh(g.mesh, full_options(g)).ok);
}

TEST(Checker, ReportsWrongTotalArea) {
  Grid g = make_grid(3);
  CheckOptions o = full_options(g);
  o.expected_area = 9 * (1 + 1e-6);
  const CheckReport r = check_mesh(g.mesh, o);
  EXPECT_EQ(r.num_errors, 1u);
  EXPECT_TRUE(has_error(r, {"total area 9 differs from the expected"})) << r.summary();
}

TEST(Checker, ReportsAreaBoundGlobalAndRegional) {
  Grid g = make_grid(2);
  CheckOptions o = full_options(g);
  o.max_area = 0.4;
  CheckReport r = check_mesh(g.mesh, o);
  EXPECT_EQ(r.num_errors, 8u);
  EXPECT_TRUE(has_error(r, {"area 0.5 exceeds the bound 0.4"})) << r.summary();

  g.mesh.regions.push_back({{0.5, 0.5}, 0, 0.25});
  g.mesh.tri_region.assign(g.mesh.num_triangles(), 0);
  g.mesh.tri_region[0] = GDMR_NONE;  // outside every region: only the global bound applies
  o.max_area = -1;
  o.regional_areas = true;
  r = check_mesh(g.mesh, o);
  EXPECT_EQ(r.num_errors, 7u) << r.summary();
  EXPECT_TRUE(has_error(r, {"exceeds the bound 0.25"}));
}

TEST(Checker, ReportsMinAngleViolation) {
  Grid g = make_grid(2);
  CheckOptions o = full_options(g);
  o.min_angle_deg = 50;
  const CheckReport r = check_mesh(g.mesh, o);
  EXPECT_EQ(r.num_errors, 8u);  // every triangle: the corners' 90-degree angles exempt nothing
  EXPECT_EQ(r.exempt_triangles, 0u);
  EXPECT_TRUE(has_error(r, {tri_prefix(g.mesh, 0), "smallest angle 45 deg is below the bound 50"})) << r.summary();
}

TEST(Checker, SmallInputAngleExemption) {
  // A wedge of 20 degrees at the origin: segments 0 (p -> A) and 1 (p -> B) meet there, 2 closes it.
  Mesh m;
  const double a = 20 * M_PI / 180;
  m.points = {{0, 0}, {10, 0}, {10 * std::cos(a), 10 * std::sin(a)}};
  m.vert_kind.assign(3, GDMR_VERT_INPUT);
  m.num_input_vertices = 3;
  m.segments = {{0, 1, 1}, {0, 2, 1}, {1, 2, 1}};
  m.add_triangle(0, 1, 2, GDMR_NONE);
  link_neighbours(m);
  m.tri_seg = {0, 2, 1};
  Pslg p;
  p.points.assign(m.points.begin(), m.points.end());
  p.segments = m.segments;
  CheckOptions o;
  o.pslg = &p;
  o.min_angle_deg = 30;
  CheckReport r = check_mesh(m, o);
  EXPECT_TRUE(r.ok) << r.summary();
  EXPECT_EQ(r.exempt_triangles, 1u);
  EXPECT_NEAR(r.min_angle_deg, 20, 1e-9);
  // Below the exemption threshold the 20-degree input angle no longer excuses it.
  o.small_angle_deg = 15;
  r = check_mesh(m, o);
  EXPECT_EQ(r.exempt_triangles, 0u);
  EXPECT_TRUE(has_error(r, {"smallest angle 20", "below the bound 30"})) << r.summary();
}

TEST(Checker, ReportsBadArraySizesWithoutCrashing) {
  Grid g = make_grid(2);
  g.mesh.tri_n.pop_back();
  const CheckReport r = check_mesh(g.mesh, full_options(g));
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(has_error(r, {"tri_n has"})) << r.summary();
}

TEST(Checker, CapsMessagesButCountsAll) {
  Grid g = make_grid(10);
  CheckOptions o = full_options(g);
  o.min_angle_deg = 50;
  const CheckReport r = check_mesh(g.mesh, o);
  EXPECT_EQ(r.num_errors, 200u);
  EXPECT_EQ(r.errors.size(), 20u);
  EXPECT_NE(r.summary().find("and 180 more"), std::string::npos);
}

TEST(Checker, LargeGridIsFast) {
  // ~500k triangles: linking and a full check must stay well inside the test budget.
  const auto t0 = std::chrono::steady_clock::now();
  Grid g = make_grid(500);
  const auto t1 = std::chrono::steady_clock::now();
  const CheckReport r = check_mesh(g.mesh, full_options(g));
  const auto t2 = std::chrono::steady_clock::now();
  EXPECT_TRUE(r.ok) << r.summary();
  const double build = std::chrono::duration<double>(t1 - t0).count();
  const double check = std::chrono::duration<double>(t2 - t1).count();
  std::printf("500x500 grid (%u triangles): build+link %.3f s, check %.3f s\n", g.mesh.num_triangles(), build,
              check);
}


}  // namespace
}  // namespace gdmr
