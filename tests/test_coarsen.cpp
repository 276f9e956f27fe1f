// The coarsening (coarsen/coarsen.h, coarsen/star_editor.h): once refinement meets the bounds, Steiner points the
// bounds do not need are removed.
//  * the editor: a removal or a collapse trial rolled back leaves the arrays bit for bit as they were; removals
//    kept without any quality test still leave a valid constrained Delaunay triangulation of the same domain;
//  * on every shared asset at -q20.7, -q30, -q33 and -q34: the checker passes with the bound (valid, Delaunay,
//    conforming to the input, area kept, every angle at least the bound but the exempt ones), the mesh is smaller
//    than refinement left it and no larger than Triangle 1.6's for the same switches
//    (bench/triangle_reference.csv);
//  * with area bounds, regional bounds, a sizing field (--coarsen) and -D the bounds hold too;
//  * inputs far from 1 in magnitude coarsen as their unit image; every backend's refined mesh coarsens alike;
//  * auto runs it with an angle bound alone; off keeps the refined mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "api/gdmr.h"
#include "backend_params.h"
#include "check/checker.h"
#include "coarsen/coarsen.h"
#include "coarsen/star_editor.h"
#include "core/geometry.h"
#include "degenerate_pslg.h"
#include "random_pslg.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/sizing_field.h"
#include "triangulate/initial_triangulation.h"
#include "two_regions_poly.h"

namespace gdmr {
namespace {

const std::string kAssets = GDMR_ASSETS_DIR;
const char* const kSharedAssets[] = {"africa",          "africa_coarse", "airfoil",      "guitar",
                                     "key",             "lake_superior", "lake_superior_coarse",
                                     "plate_with_hole", "small_angles",  "square_holes"};

RefineOptions quality(double q) {
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = q;
  return o;
}

// Triangle 1.6's triangle count for `switches` on `name`, from bench/triangle_reference.csv; 0 when not listed.
uint64_t triangle_count(const std::string& name, const std::string& switches) {
  static std::map<std::string, uint64_t> counts;
  if (counts.empty()) {
    std::ifstream in(std::string(GDMR_BENCH_DIR) + "/triangle_reference.csv");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::stringstream ss(line);
      std::string a, s, n;
      std::getline(ss, a, ',');
      std::getline(ss, s, ',');
      std::getline(ss, n, ',');
      if (!n.empty() && std::isdigit(static_cast<unsigned char>(n[0]))) counts[a + " " + s] = std::stoull(n);
    }
  }
  const auto it = counts.find(name + " " + switches);
  return it == counts.end() ? 0 : it->second;
}

struct Refined {
  Pslg pslg;
  InitialTriangulation init;
  RefineReport report;
};

Refined refine_asset(const std::string& backend, const std::string& name, const RefineOptions& opt) {
  Refined r{read_asset(name), {}, {}};
  r.init = triangulate(r.pslg, {});
  r.report = refine_on(backend, r.init.mesh, opt);
  return r;
}

bool same_arrays(const Mesh& a, const Mesh& b) {
  return a.points == b.points && a.vert_kind == b.vert_kind && a.tri_v == b.tri_v && a.tri_n == b.tri_n &&
         a.tri_seg == b.tri_seg && a.tri_region == b.tri_region;
}

TEST(StarEditor, RolledBackTrialsLeaveTheMeshBitForBit) {
  Refined r = refine_asset("cpu", "guitar", quality(30));
  Mesh& m = r.init.mesh;
  const Mesh before = m;
  StarEditor ed(m);
  std::vector<uint32_t> ring;
  int removals = 0, inserts = 0;
  for (uint32_t v = m.num_input_vertices; v < m.num_vertices(); ++v) {
    if (m.vert_kind[v] != GDMR_VERT_FREE || !ed.star(v, ring)) continue;
    const StarEditor::Mark mk = ed.mark();
    if (!ed.remove_vertex(v)) continue;
    ++removals;
    // Put it back at the centroid of one of its old triangles, from whichever new triangle holds that point.
    const uint32_t t0 = ring[0];
    const Vec2 p = (before.points[before.v(t0, 0)] + before.points[before.v(t0, 1)] + before.points[before.v(t0, 2)]) *
                   (1.0 / 3.0);
    ed.place_vertex(v, p);
    for (uint32_t t = static_cast<uint32_t>(mk.triangles); t < m.num_triangles(); ++t)
      if (ed.alive_triangle(t) && ed.insert_vertex(v, t, false)) {
        ++inserts;
        break;
      }
    ed.rollback(mk);
    ASSERT_TRUE(same_arrays(m, before)) << "after the trial at vertex " << v;
  }
  EXPECT_GT(removals, 100);
  EXPECT_GT(inserts, 50);
}

// Removals kept whatever the triangles they leave (no quality test): what remains is still a valid constrained
// Delaunay triangulation of the domain, which only the retriangulation of each link can have made so.
TEST(StarEditor, KeptRemovalsLeaveAConstrainedDelaunayTriangulation) {
  for (const char* name : {"guitar", "africa_coarse", "square_holes"}) {
    SCOPED_TRACE(name);
    Refined r = refine_asset("cpu", name, quality(30));
    Mesh& m = r.init.mesh;
    const uint32_t vertices = m.num_vertices();
    StarEditor ed(m);
    int removed = 0;
    for (uint32_t v = m.num_input_vertices; v < m.num_vertices(); v += 2)
      if (m.vert_kind[v] == GDMR_VERT_FREE && ed.remove_vertex(v)) {
        ed.commit();
        ++removed;
      }
    ed.compact();
    EXPECT_GT(removed, 20);
    EXPECT_EQ(m.num_vertices(), vertices - removed);
    CheckOptions c;
    c.pslg = &r.pslg;
    c.delaunay = true;
    c.expected_area = r.init.domain_area;
    const CheckReport check = check_mesh(m, c);
    EXPECT_TRUE(check.ok) << check.summary();
  }
}

// The issue-14 table's angle bounds on every shared asset: the bound holds, and the mesh is no larger than
// Triangle 1.6's for the same switches (docs/BENCHMARKS.md has every row).
TEST(Coarsen, EveryAssetKeepsItsBoundWithNoMoreTrianglesThanTriangle) {
  for (const char* name : kSharedAssets)
    for (double q : {20.7, 30.0, 33.0, 34.0}) {
      char sw[32];
      std::snprintf(sw, sizeof sw, "-pq%g", q);
      SCOPED_TRACE(std::string(name) + " " + sw);
      const RefineOptions opt = quality(q);
      Refined r = refine_asset("cpu", name, opt);
      ASSERT_TRUE(meets_bounds(r.report)) << r.report.stop_message;
      const uint64_t refined = r.init.mesh.num_triangles();
      TriangleCensus census;
      const CoarsenReport c = coarsen(r.init.mesh, opt, &census);
      EXPECT_EQ(c.triangles_before, refined);
      EXPECT_EQ(c.triangles_after, r.init.mesh.num_triangles());
      EXPECT_EQ(c.triangles_before - c.triangles_after, 2 * (c.removed + c.collapsed));
      EXPECT_LE(c.triangles_after, refined);
      EXPECT_EQ(census.poor, 0u);
      const CheckReport check = check_mesh(r.init.mesh, converged_checks(r.pslg, r.init, opt));
      EXPECT_TRUE(check.ok) << check.summary();
      const uint64_t triangle = triangle_count(name, sw);
      ASSERT_GT(triangle, 0u);
      EXPECT_LE(c.triangles_after, triangle) << "refined " << refined;
    }
}

TEST(Coarsen, AreaRegionalAndSizingBoundsHold) {
  struct Case {
    const char* what;
    RefineOptions opt;
  };
  const std::string two = ::testing::TempDir() + "/coarsen_two_regions.poly";
  std::ofstream(two) << kTwoRegions;
  Pslg regions = read_pslg(two);
  std::vector<std::string> warnings;
  validate_pslg(regions, warnings);
  std::vector<Case> cases;
  RefineOptions a = quality(30);
  a.max_area = 20;
  cases.push_back({"lake_superior -q30a20", a});
  RefineOptions reg = quality(25);
  reg.regional_areas = true;
  cases.push_back({"two regions -q25a", reg});
  RefineOptions sized = quality(28);
  cases.push_back({"airfoil -q28 sizing field", sized});
  RefineOptions d = quality(25);
  d.conforming = true;
  d.diametral_lenses = false;
  cases.push_back({"guitar -q25 -D", d});
  for (Case& k : cases) {
    SCOPED_TRACE(k.what);
    const std::string w = k.what;
    Pslg p = w.rfind("two", 0) == 0 ? regions : read_asset(w.substr(0, w.find(' ')));
    TriangulateOptions topt;
    topt.conforming = k.opt.conforming;
    InitialTriangulation init = triangulate(p, topt);
    if (w.find("sizing") != std::string::npos) {
      SizingSpec spec;
      spec.max_size = 0.05;
      k.opt.sizing = std::make_shared<const SizingGrid>(SizingGrid::build(spec, init.mesh));
    }
    k.opt.coarsen = RefineOptions::Coarsen::kOn;
    ASSERT_TRUE(k.opt.coarsen_on());
    const RefineReport rep = refine_on("cpu", init.mesh, k.opt);
    ASSERT_TRUE(meets_bounds(rep)) << rep.stop_message;
    const std::vector<uint32_t> regions_before(init.mesh.tri_region.begin(), init.mesh.tri_region.end());
    TriangleCensus census;
    const CoarsenReport c = coarsen(init.mesh, k.opt, &census);
    // The two squares' bounds make a uniform mesh with no point to spare; the others lose some.
    if (w.rfind("two", 0) == 0)
      EXPECT_LE(c.triangles_after, c.triangles_before);
    else
      EXPECT_LT(c.triangles_after, c.triangles_before);
    EXPECT_EQ(census.poor, 0u);
    CheckOptions checks = converged_checks(p, init, k.opt);
    checks.conforming = k.opt.conforming;
    const CheckReport check = check_mesh(init.mesh, checks);
    EXPECT_TRUE(check.ok) << check.summary();
    std::printf("[ coarsen ] %-28s %llu -> %llu triangles\n", k.what,
                static_cast<unsigned long long>(c.triangles_before), static_cast<unsigned long long>(c.triangles_after));
  }
}

// Far from 1 in magnitude the coarsening works in the refiner's scaled frame: the mesh is the unit mesh scaled
// (the shape tests/test_degenerate.cpp refines at such scales, slanted so that split points round).
TEST(Coarsen, ScaledInputsCoarsenAsTheirUnitImage) {
  RefineOptions opt = quality(33);
  opt.max_area = 0.01;  // enough triangles for the coarsening to find points to spare
  const Pslg unit_input = degenerate::holed_rectangle(0.5);
  InitialTriangulation unit = triangulate(unit_input, {});
  ASSERT_TRUE(meets_bounds(refine_on("cpu", unit.mesh, opt)));
  const CoarsenReport cu = coarsen(unit.mesh, opt);
  EXPECT_GT(cu.removed + cu.collapsed, 0u);
  for (int e : {-500, -300, 300, 500}) {  // the area bound scales by 4^e: within double range
    SCOPED_TRACE(e);
    const Pslg p = degenerate::transformed(unit_input, std::ldexp(1.0, e), {0, 0}, "scaled");
    RefineOptions o = opt;
    o.max_area = std::ldexp(opt.max_area, 2 * e);
    InitialTriangulation init = triangulate(p, {});
    ASSERT_TRUE(meets_bounds(refine_on("cpu", init.mesh, o)));
    const CoarsenReport c = coarsen(init.mesh, o);
    EXPECT_EQ(c.triangles_after, cu.triangles_after);
    ASSERT_EQ(init.mesh.tri_v, unit.mesh.tri_v);
    ASSERT_EQ(init.mesh.points.size(), unit.mesh.points.size());
    for (size_t k = 0; k < init.mesh.points.size(); ++k) {
      ASSERT_EQ(init.mesh.points[k].x, std::ldexp(unit.mesh.points[k].x, e)) << k;
      ASSERT_EQ(init.mesh.points[k].y, std::ldexp(unit.mesh.points[k].y, e)) << k;
    }
    for (size_t k = 0; k < p.points.size(); ++k) ASSERT_TRUE(init.mesh.points[k] == p.points[k]);
  }
}

// Random PSLGs (holes, interior chords, slivers of 5-20 degrees between segments) and inputs with angles of 0.1-0.001
// degrees: whatever the input, the coarsened mesh passes the checker with the bounds refinement met.
TEST(Coarsen, RandomAndTinyAngleInputsKeepTheirBounds) {
  auto run = [](Pslg p, RefineOptions opt, const std::string& what) {
    SCOPED_TRACE(what);
    std::vector<std::string> warnings;
    validate_pslg(p, warnings);
    InitialTriangulation init = triangulate(p, {});
    opt.quality = true;
    opt.max_steiner = 1'000'000;
    const RefineReport rep = refine_on("cpu", init.mesh, opt);
    if (!meets_bounds(rep)) return uint64_t(0);
    TriangleCensus census;
    const CoarsenReport c = coarsen(init.mesh, opt, &census);
    EXPECT_EQ(census.poor, 0u);
    const CheckReport check = check_mesh(init.mesh, converged_checks(p, init, opt));
    EXPECT_TRUE(check.ok) << check.summary();
    return c.triangles_before - c.triangles_after;
  };
  uint64_t removed = 0;
  const double bounds[] = {20.7, 28, 33, 34};
  for (uint64_t seed = 0; seed < 48 && !HasFailure(); ++seed) {
    RandomPslgOptions o;
    o.small_angle_v = seed % 2 == 1;
    const RandomPslg r = random_pslg(7000 + seed, o);
    RefineOptions opt;
    opt.min_angle_deg = bounds[seed % 4];
    if (seed % 6 == 5) opt.max_area = r.area_estimate / 300;
    removed += run(r.pslg, opt, r.describe() + ", -q" + std::to_string(opt.min_angle_deg));
  }
  EXPECT_GT(removed, 1000u);
  using degenerate::square_with;
  for (double q : {30.0, 33.0}) {
    RefineOptions opt;
    opt.min_angle_deg = q;
    run(square_with({{0.5, 0.9}, {0.5, 1e-6}}, {{4, 5}}), opt, "slit ending 1e-6 from a segment");
    for (double deg : {0.1, 0.001}) {
      const double a = deg * M_PI / 180;
      run(square_with({{0.2, 0.5}, {0.9, 0.5}, {0.2 + 0.7 * std::cos(a), 0.5 + 0.7 * std::sin(a)}}, {{4, 5}, {4, 6}}),
          opt, "vee of " + std::to_string(deg) + " deg");
    }
  }
}

class CoarsenOnBackends : public ::testing::TestWithParam<std::string> {};

// Every backend refines to the reference's mesh bit for bit (tests/test_point_rules.cpp), so the coarsening, a
// function of that mesh, gives the same mesh after every backend.
TEST_P(CoarsenOnBackends, EveryBackendsMeshCoarsensAlike) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  for (double q : {25.0, 33.0}) {
    SCOPED_TRACE(q);
    const RefineOptions opt = quality(q);
    Refined gpu = refine_asset(GetParam(), "guitar", opt);
    Refined ref = refine_asset("cpu", "guitar", opt);
    coarsen(gpu.init.mesh, opt);
    coarsen(ref.init.mesh, opt);
    EXPECT_TRUE(same_arrays(gpu.init.mesh, ref.init.mesh));
  }
}
INSTANTIATE_TEST_SUITE_P(Backends, CoarsenOnBackends, ::testing::ValuesIn(test_backends()), backend_param_name);

// The API runs it after refinement where the angle bound alone sets the size (auto), with any bounds when asked,
// never when switched off, and never after a run that stopped before the bounds held.
TEST(Coarsen, TheApiRunsItWhereAsked) {
  MeshOptions o;
  o.min_angle_deg = 30;
  o.backend = "cpu";
  auto run = [](const MeshOptions& opt) {
    Mesher m(read_input(kAssets + "/key.poly"), opt);
    m.run();
    EXPECT_TRUE(m.check().ok) << m.check().summary();
    return std::make_pair(m.report().coarsen, m.mesh().num_triangles());
  };
  auto [autoc, autot] = run(o);
  EXPECT_TRUE(autoc.ran);
  EXPECT_EQ(autot, autoc.triangles_after);
  EXPECT_LT(autoc.triangles_after, autoc.triangles_before);
  o.coarsen = RefineOptions::Coarsen::kOff;
  auto [offc, offt] = run(o);
  EXPECT_FALSE(offc.ran);
  EXPECT_EQ(offt, autoc.triangles_before);
  o.coarsen = RefineOptions::Coarsen::kAuto;
  o.max_area = 0.01;
  EXPECT_FALSE(run(o).first.ran);  // an area bound: auto leaves it off
  o.coarsen = RefineOptions::Coarsen::kOn;
  const auto [onc, ont] = run(o);
  EXPECT_TRUE(onc.ran);
  EXPECT_EQ(ont, onc.triangles_after);
  o.coarsen = RefineOptions::Coarsen::kAuto;
  o.max_area = -1;
  o.max_steiner = 5;  // stops at the cap, before the bound holds
  EXPECT_FALSE(run(o).first.ran);
}

}  // namespace
}  // namespace gdmr
