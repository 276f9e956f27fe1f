// Properties of the refinement driver and backend beyond "the result passes the checker": determinism, the stop
// criteria (-S Steiner cap, iteration cap, the paper's mean-quality stop), the switches that change where points
// may go (--no-shells, -Y, -YY), and one large run.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "backend_params.h"
#include "check/checker.h"
#include "check/quality_stats.h"
#include "core/geometry.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "random_pslg.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

// Assets whose smallest input angle is at least 60 degrees (assets/PROVENANCE.md): no shells, no exemptions.
const char* const kWideAngleAssets[] = {"plate_with_hole", "plate_with_hole_fine", "airfoil", "guitar", "key",
                                        "square_holes"};

// Checks that hold for any mesh the refiner leaves, converged or stopped early: valid topology, a constrained
// Delaunay triangulation of the whole domain that respects every segment and hole. No bounds.
void expect_valid_cdt(const Mesh& m, const Pslg& p, double domain_area) {
  CheckOptions c;
  c.pslg = &p;
  c.delaunay = true;
  c.expected_area = domain_area;
  const CheckReport r = check_mesh(m, c);
  EXPECT_TRUE(r.ok) << r.num_errors << " errors:\n" << r.summary();
}

// Bit-for-bit equality of two meshes (coordinates compared by representation, so -0.0 != 0.0 and NaN == NaN).
void expect_identical(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(Vec2)), 0) << "points differ";
  EXPECT_EQ(a.vert_kind, b.vert_kind);
  EXPECT_EQ(a.tri_v, b.tri_v);
  EXPECT_EQ(a.tri_n, b.tri_n);
  EXPECT_EQ(a.tri_seg, b.tri_seg);
  EXPECT_EQ(a.tri_region, b.tri_region);
  EXPECT_EQ(a.num_input_vertices, b.num_input_vertices);
}

// Mean of 4 sqrt(3) A / (l0^2 + l1^2 + l2^2), computed here rather than trusted from the refiner's census.
double mean_quality(const Mesh& m) {
  double sum = 0;
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    const Vec2 a = m.points[m.v(t, 0)], b = m.points[m.v(t, 1)], c = m.points[m.v(t, 2)];
    const double l = dist2(a, b) + dist2(b, c) + dist2(c, a);
    sum += 4 * std::sqrt(3.0) * (0.5 * area2(a, b, c)) / l;
  }
  return sum / m.num_triangles();
}

class RefineProperties : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { GDMR_SKIP_IF_UNAVAILABLE(backend()); }
  const std::string& backend() const { return GetParam(); }
};

// --- determinism ----------------------------------------------------------------------------------------------

TEST_P(RefineProperties, SameInputSameMeshBitForBit) {
  struct Case {
    Pslg pslg;
    RefineOptions opt;
    const char* what;
  };
  std::vector<Case> cases;
  {
    RefineOptions o;
    o.quality = true;
    o.min_angle_deg = 30;
    o.max_area = 20;
    cases.push_back({read_asset("lake_superior"), o, "lake_superior -q30 -a20"});
    o.min_angle_deg = 33;
    o.max_area = -1;
    cases.push_back({read_asset("small_angles"), o, "small_angles -q33"});
    o.max_area = 0.001;
    cases.push_back({random_pslg(42).pslg, o, "random seed 42 -q33 -a0.001"});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    InitialTriangulation a = triangulate(c.pslg, {}), b = triangulate(c.pslg, {});
    expect_identical(a.mesh, b.mesh);  // the starting point first
    const RefineReport ra = refine_on(backend(), a.mesh, c.opt);
    const RefineReport rb = refine_on(backend(), b.mesh, c.opt);
    expect_identical(a.mesh, b.mesh);
    EXPECT_EQ(ra.iterations, rb.iterations);
    EXPECT_EQ(ra.steiner_points, rb.steiner_points);
    ASSERT_EQ(ra.per_iteration.size(), rb.per_iteration.size());
    for (size_t i = 0; i < ra.per_iteration.size(); ++i) {
      EXPECT_EQ(ra.per_iteration[i].candidates, rb.per_iteration[i].candidates) << "iteration " << i;
      EXPECT_EQ(ra.per_iteration[i].winners, rb.per_iteration[i].winners) << "iteration " << i;
      EXPECT_EQ(ra.per_iteration[i].flips, rb.per_iteration[i].flips) << "iteration " << i;
    }
  }
}

// Driving the refiner one step at a time (the viewer's way) gives exactly what run() gives.
TEST_P(RefineProperties, StepwiseEqualsRun) {
  const Pslg p = read_asset("key");
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = 32;
  o.max_area = 0.002;
  InitialTriangulation a = triangulate(p, {}), b = triangulate(p, {});
  refine_on(backend(), a.mesh, o);
  auto be = make_test_backend(backend());
  Refiner r(*be, b.mesh, o);
  uint32_t steps = 0;
  while (r.step()) ++steps;
  be->fetch(b.mesh);
  EXPECT_TRUE(r.done());
  EXPECT_EQ(r.report().stop, StopReason::kConverged);
  EXPECT_EQ(steps, r.report().iterations);  // every step but the last (which found nothing to do) inserted points
  expect_identical(a.mesh, b.mesh);
}

// Refining a converged mesh again with the same bounds has nothing to do.
TEST_P(RefineProperties, RefiningAConvergedMeshAddsNothing) {
  for (const char* name : {"airfoil", "small_angles", "lake_superior_coarse"}) {
    SCOPED_TRACE(name);
    const Pslg p = read_asset(name);
    RefineOptions o;
    o.quality = true;
    o.min_angle_deg = 30;
    InitialTriangulation init = triangulate(p, {});
    ASSERT_EQ(refine_on(backend(), init.mesh, o).stop, StopReason::kConverged);
    const Mesh once = init.mesh;
    const RefineReport again = refine_on(backend(), init.mesh, o);
    EXPECT_EQ(again.stop, StopReason::kConverged);
    EXPECT_EQ(again.steiner_points, 0u);
    EXPECT_EQ(again.iterations, 0u);
    expect_identical(once, init.mesh);
  }
}

// Multiplying every coordinate by a power of two is exact, and so is every step of refinement on the scaled input
// (products, quotients and roots scale exactly, the predicates are exact, power-of-two shells stay powers of two):
// the refined mesh must be the same mesh, scaled. Any difference means some decision depends on an absolute
// magnitude (a fixed epsilon, a squared-length product that under- or overflows).
TEST_P(RefineProperties, PowerOfTwoScalingCommutes) {
  for (const char* name : {"key", "small_angles", "lake_superior_coarse"}) {
    const Pslg p = read_asset(name);
    RefineOptions o;
    o.quality = true;
    o.min_angle_deg = 30;
    InitialTriangulation ref = triangulate(p, {});
    const double area0 = ref.domain_area / 2000;
    o.max_area = area0;
    refine_on(backend(), ref.mesh, o);
    for (int e : {-150, -40, -12, 12, 40, 150}) {
      SCOPED_TRACE(std::string(name) + " scaled by 2^" + std::to_string(e));
      Pslg q = p;
      for (Vec2& v : q.points) v = {std::ldexp(v.x, e), std::ldexp(v.y, e)};
      for (Hole& h : q.holes) h.p = {std::ldexp(h.p.x, e), std::ldexp(h.p.y, e)};
      InitialTriangulation init = triangulate(q, {});
      o.max_area = std::ldexp(area0, 2 * e);
      refine_on(backend(), init.mesh, o);
      const Mesh& m = init.mesh;
      ASSERT_EQ(m.num_vertices(), ref.mesh.num_vertices());
      EXPECT_EQ(m.tri_v, ref.mesh.tri_v);
      EXPECT_EQ(m.tri_n, ref.mesh.tri_n);
      EXPECT_EQ(m.tri_seg, ref.mesh.tri_seg);
      EXPECT_EQ(m.vert_kind, ref.mesh.vert_kind);
      uint32_t moved = 0;
      for (uint32_t v = 0; v < m.num_vertices(); ++v)
        moved += !(m.points[v] == Vec2{std::ldexp(ref.mesh.points[v].x, e), std::ldexp(ref.mesh.points[v].y, e)});
      EXPECT_EQ(moved, 0u);
    }
  }
}

// --- stop criteria --------------------------------------------------------------------------------------------

// -S: exactly `cap` Steiner points, then stop; the mesh is still a valid CDT of the domain.
TEST_P(RefineProperties, SteinerCapIsExact) {
  const Pslg p = read_asset("airfoil");
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = 33;  // needs about 340 points with off-centres in the graded order
  for (int64_t cap : {0, 1, 7, 100, 300}) {
    SCOPED_TRACE("-S" + std::to_string(cap));
    InitialTriangulation init = triangulate(p, {});
    const uint32_t before = init.mesh.num_vertices();
    o.max_steiner = cap;
    const RefineReport r = refine_on(backend(), init.mesh, o);
    EXPECT_EQ(r.stop, StopReason::kSteinerCap) << r.stop_message;
    EXPECT_EQ(r.steiner_points, static_cast<uint64_t>(cap));
    EXPECT_EQ(init.mesh.num_vertices() - before, static_cast<uint32_t>(cap));
    EXPECT_EQ(init.mesh.vert_kind.size(), init.mesh.points.size());
    expect_valid_cdt(init.mesh, p, init.domain_area);
  }
  // A cap the run never reaches changes nothing.
  InitialTriangulation free_run = triangulate(p, {}), capped = triangulate(p, {});
  o.max_steiner = -1;
  const RefineReport rf = refine_on(backend(), free_run.mesh, o);
  o.max_steiner = static_cast<int64_t>(rf.steiner_points) + 1;
  const RefineReport rc = refine_on(backend(), capped.mesh, o);
  EXPECT_EQ(rc.stop, StopReason::kConverged);
  expect_identical(free_run.mesh, capped.mesh);
}

TEST_P(RefineProperties, IterationCap) {
  const Pslg p = read_asset("lake_superior");
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = 30;
  for (int64_t cap : {0, 1, 7, 20}) {
    SCOPED_TRACE("--max-iterations " + std::to_string(cap));
    InitialTriangulation init = triangulate(p, {});
    o.max_iterations = cap;
    const RefineReport r = refine_on(backend(), init.mesh, o);
    EXPECT_EQ(r.stop, StopReason::kIterationCap) << r.stop_message;
    EXPECT_EQ(r.iterations, static_cast<uint32_t>(cap));
    EXPECT_EQ(r.per_iteration.size(), static_cast<size_t>(cap));
    if (cap == 0) {
      EXPECT_EQ(r.steiner_points, 0u);
    }
    expect_valid_cdt(init.mesh, p, init.domain_area);
  }
}

// The paper's criterion: refine until the mean shape quality reaches 0.8. The stop must be for that reason, the
// mean measured independently must really be >= 0.8, and it must come before plain -q33 refinement would finish.
TEST_P(RefineProperties, MeanQualityStop) {
  for (const char* name : {"plate_with_hole_fine", "airfoil", "africa", "guitar", "lake_superior", "square_holes"}) {
    SCOPED_TRACE(name);
    const Pslg p = read_asset(name);
    RefineOptions o;
    o.quality = true;
    o.min_angle_deg = 33;
    InitialTriangulation full = triangulate(p, {}), init = triangulate(p, {});
    ASSERT_LT(mean_quality(init.mesh), 0.8);  // otherwise this case tests nothing
    const RefineReport rf = refine_on(backend(), full.mesh, o);
    o.mean_quality_stop = 0.8;
    const RefineReport r = refine_on(backend(), init.mesh, o);
    EXPECT_EQ(r.stop, StopReason::kMeanQuality) << r.stop_message;
    const double mq = mean_quality(init.mesh);
    EXPECT_GE(mq, 0.8);
    EXPECT_NEAR(mq, quality_stats(init.mesh).mean_quality, 1e-12);
    EXPECT_LT(r.iterations, rf.iterations);
    expect_valid_cdt(init.mesh, p, init.domain_area);
    std::printf("[ mean q   ] %-20s mean quality %.4f after %u iterations (%u triangles); -q33 to the end: %u iterations\n",
                name, mq, r.iterations, init.mesh.num_triangles(), rf.iterations);
  }
}

// --- where points may go --------------------------------------------------------------------------------------

// Without concentric shells (midpoint splits only) Ruppert's algorithm still terminates when no two segments meet
// below 60 degrees: on those inputs --no-shells must converge with the bounds met and nothing exempt.
TEST_P(RefineProperties, NoShellsOnWideAngleInputs) {
  for (const char* name : kWideAngleAssets) {
    for (double q : {20.7, 30.0}) {
      SCOPED_TRACE(std::string(name) + " --no-shells -q" + std::to_string(q));
      const Pslg p = read_asset(name);
      RefineOptions o;
      o.quality = true;
      o.min_angle_deg = q;
      o.concentric_shells = false;
      o.max_steiner = 1'000'000;
      InitialTriangulation init = triangulate(p, {});
      const RefineReport r = refine_on(backend(), init.mesh, o);
      EXPECT_EQ(r.stop, StopReason::kConverged) << r.stop_message;
      EXPECT_EQ(r.final.poor, 0u);
      const CheckReport c = check_mesh(init.mesh, converged_checks(p, init, o));
      EXPECT_TRUE(c.ok) << c.summary();
      EXPECT_EQ(c.exempt_triangles, 0u);
    }
  }
}

// Per-region area bounds (-a without a number): a square cut in two by an interior segment, the left half limited
// to 1e-3 and the right to 1e-2, together with a global bound that is tighter than the right half's.
TEST_P(RefineProperties, RegionalAreaBounds) {
  Pslg p;
  p.points = {{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0.5, 1}, {0, 1}};
  p.point_markers.assign(6, 1);
  p.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 4, 1}, {4, 5, 1}, {5, 0, 1}, {1, 4, 0}};
  p.regions = {{{0.25, 0.5}, 1, 1e-3}, {{0.75, 0.5}, 2, 1e-2}};
  p.has_segments_section = true;
  for (double global : {-1.0, 4e-3}) {
    SCOPED_TRACE("global bound " + std::to_string(global));
    InitialTriangulation init = triangulate(p, {});
    RefineOptions o;
    o.quality = true;
    o.min_angle_deg = 25;
    o.regional_areas = true;
    o.max_area = global;
    const RefineReport r = refine_on(backend(), init.mesh, o);
    EXPECT_EQ(r.stop, StopReason::kConverged);
    const CheckReport c = check_mesh(init.mesh, converged_checks(p, init, o));
    EXPECT_TRUE(c.ok) << c.summary();
    // Each half holds triangles of its own region only, and the looser half really is coarser.
    double left_max = 0, right_max = 0;
    for (uint32_t t = 0; t < init.mesh.num_triangles(); ++t) {
      const Mesh& m = init.mesh;
      const Vec2 a = m.points[m.v(t, 0)], b = m.points[m.v(t, 1)], cc = m.points[m.v(t, 2)];
      const bool left = (a.x + b.x + cc.x) / 3 < 0.5;
      ASSERT_LT(m.tri_region[t], m.regions.size());
      EXPECT_EQ(m.regions[m.tri_region[t]].attribute, left ? 1 : 2) << "triangle " << t;
      (left ? left_max : right_max) = std::max(left ? left_max : right_max, 0.5 * area2(a, b, cc));
    }
    EXPECT_LE(left_max, 1e-3 * (1 + 1e-12));
    EXPECT_LE(right_max, (global > 0 ? global : 1e-2) * (1 + 1e-12));
    EXPECT_GT(right_max, 1e-3);
  }
}

// Segments with the exterior or a hole on one side (the mesh boundary): the segment ids of edges without a twin.
std::vector<bool> boundary_segments(const Mesh& m) {
  std::vector<bool> b(m.segments.size(), false);
  for (uint32_t e = 0; e < 3 * m.num_triangles(); ++e)
    if (m.tri_n[e] == GDMR_NONE && m.tri_seg[e] != GDMR_NONE) b[m.tri_seg[e]] = true;
  return b;
}

struct YRun {
  RefineReport report;
  uint64_t on_boundary = 0, on_interior_segments = 0, free = 0;
};

// Refines with -Y / -YY and counts where the Steiner points went; checks the mesh is a valid CDT.
YRun run_no_boundary_steiner(const std::string& backend, const Pslg& p, int level, double q, double area) {
  YRun out;
  InitialTriangulation init = triangulate(p, {});
  const std::vector<bool> boundary = boundary_segments(init.mesh);
  const uint32_t first = init.mesh.num_vertices();
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = q;
  o.max_area = area;
  o.no_boundary_steiner = level;
  o.max_steiner = 2'000'000;
  out.report = refine_on(backend, init.mesh, o);
  for (uint32_t v = first; v < init.mesh.num_vertices(); ++v) {
    const uint32_t k = init.mesh.vert_kind[v];
    if (k == GDMR_VERT_FREE) ++out.free;
    else if (k < boundary.size() && boundary[k]) ++out.on_boundary;
    else ++out.on_interior_segments;
  }
  expect_valid_cdt(init.mesh, p, init.domain_area);
  // Every boundary segment is still a single mesh edge: nothing was inserted on it, not even unrecorded.
  for (uint32_t s = 0; s < init.mesh.segments.size(); ++s) {
    if (!boundary[s]) continue;
    uint32_t edges = 0;
    for (uint32_t e = 0; e < 3 * init.mesh.num_triangles(); ++e) edges += init.mesh.tri_seg[e] == s;
    EXPECT_EQ(edges, 1u) << "boundary segment " << s << " is split into " << edges << " mesh edges";
  }
  return out;
}

TEST_P(RefineProperties, NoBoundarySteinerPoints) {
  struct Case {
    Pslg pslg;
    double q, area;
    const char* what;
  };
  const std::vector<Case> cases = {
      {read_asset("small_angles"), 25, 0.05, "small_angles (interior fan and V)"},
      {read_asset("key"), 30, -1, "key"},
      {read_asset("lake_superior_coarse"), 25, 50, "lake_superior_coarse"},
      {random_pslg(3).pslg, 28, -1, "random seed 3"},
      {random_pslg(11).pslg, 28, -1, "random seed 11"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const YRun y = run_no_boundary_steiner(backend(), c.pslg, 1, c.q, c.area);
    EXPECT_EQ(y.on_boundary, 0u);
    EXPECT_EQ(y.report.stop, StopReason::kConverged) << y.report.stop_message;
    const YRun yy = run_no_boundary_steiner(backend(), c.pslg, 2, c.q, c.area);
    EXPECT_EQ(yy.on_boundary, 0u);
    EXPECT_EQ(yy.on_interior_segments, 0u);
    EXPECT_EQ(yy.report.stop, StopReason::kConverged) << yy.report.stop_message;
    std::printf("[ -Y       ] %-34s -Y: %llu free + %llu on interior segments, %llu poor left; -YY: %llu free, %llu poor left\n",
                c.what, static_cast<unsigned long long>(y.free),
                static_cast<unsigned long long>(y.on_interior_segments),
                static_cast<unsigned long long>(y.report.final.poor), static_cast<unsigned long long>(yy.free),
                static_cast<unsigned long long>(yy.report.final.poor));
  }
}

// --- reductions of failures the random suites found --------------------------------------------------------

// A quadrilateral whose corner at the origin is 98.85 degrees between segments of lengths 1 and 0.7136 (found as
// random seed 1015 with a V, at -q33). Refinement halves the two subsegments at that corner in turn and keeps their
// length ratio at 0.7136, so the corner triangle always has a 32.4 degree angle: its circumcentre encroaches the
// longer corner subsegment, whose split recreates the same triangle at half the size. Triangle escapes this by
// splitting on concentric shells at every vertex where two segments meet, whatever their angle.
TEST_P(RefineProperties, ObtuseCornerAtQ33Terminates) {
  const double th = 98.85 * 3.14159265358979323846 / 180, rho = 0.7136;
  Pslg p;
  p.points = {{0, 0}, {1, 0}, {1, 1}, {rho * std::cos(th), rho * std::sin(th)}};
  p.point_markers.assign(4, 1);
  p.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
  p.has_segments_section = true;
  InitialTriangulation init = triangulate(p, {});
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = 33;
  o.max_area = 0.01;
  o.max_steiner = 5'000;  // the area bound alone needs ~100 points: a runaway hits this cap quickly
  const RefineReport r = refine_on(backend(), init.mesh, o);
  EXPECT_EQ(r.stop, StopReason::kConverged) << r.stop_message;
  EXPECT_EQ(r.final.poor, 0u);
  double nearest = INFINITY;
  for (uint32_t v = 4; v < init.mesh.num_vertices(); ++v)
    nearest = std::min(nearest, std::sqrt(dist2(init.mesh.points[v], {0, 0})));
  // The domain's local feature size is ~0.5 everywhere: nothing needs points closer than ~0.01 to the corner.
  EXPECT_GT(nearest, 1e-3) << init.mesh.num_vertices() << " vertices";
  const CheckReport c = check_mesh(init.mesh, converged_checks(p, init, o));
  EXPECT_TRUE(c.ok) << c.summary();
}

// --- one large run --------------------------------------------------------------------------------------------

// ~200k triangles: lake_superior at -q30 with an area bound, checked in full.
TEST_P(RefineProperties, LargeLakeSuperior) {
  const Pslg p = read_asset("lake_superior");
  InitialTriangulation init = triangulate(p, {});
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = 30;
  o.max_area = init.domain_area / 130000;
  const auto t0 = std::chrono::steady_clock::now();
  const RefineReport r = refine_on(backend(), init.mesh, o);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.stop, StopReason::kConverged) << r.stop_message;
  EXPECT_EQ(r.final.poor, 0u);
  EXPECT_GE(init.mesh.num_triangles(), 150000u);
  EXPECT_LE(init.mesh.num_triangles(), 300000u);
  const CheckReport c = check_mesh(init.mesh, converged_checks(p, init, o));
  EXPECT_TRUE(c.ok) << c.summary();
  std::printf("[ large    ] lake_superior -q30 -a%.4g: %u triangles, %u iterations, min angle %.3f, refine %.2f s\n",
              o.max_area, init.mesh.num_triangles(), r.iterations, c.min_angle_deg, secs);
}

INSTANTIATE_TEST_SUITE_P(Backends, RefineProperties, ::testing::ValuesIn(test_backends()), backend_param_name);

}  // namespace
}  // namespace gdmr
