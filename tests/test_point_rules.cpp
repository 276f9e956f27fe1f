// The Steiner point rules of issue 14 (core/rules_math.h, refine/rule_params.h, refine/convergence_watch.h):
//  * the off-centre: where it is chosen, on the shortest edge's bisector, on the triangle's side, at off |pq| from
//    the midpoint, and the triangle it makes with that edge meets the angle bound; the circumcentre otherwise;
//  * the diametral lens: encroachment exactly when the angle at the point is at least 180 - 2 theta;
//  * on the assets: off-centres meet the bounds with fewer triangles than circumcentres; in the graded order
//    (shortest edge first, points spaced) within 10% of Triangle 1.6's counts (../shared/data/triangle_reference.csv)
//    and below the worst-first order's; -q34 ends with the bound on every backend; every backend's mesh is the
//    reference's, bit for bit, in both orders;
//  * the non-convergence stop: a bound no rule reaches (-q36) ends with kNotConverging, bounded in size.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "backend_params.h"
#include "check/checker.h"
#include "core/geometry.h"
#include "core/rules_math.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/convergence_watch.h"
#include "refine/driver.h"
#include "refine/rule_params.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

double angle_at(Vec2 v, Vec2 p, Vec2 q) {
  const Vec2 a = p - v, b = q - v;
  return std::atan2(std::fabs(cross(a, b)), dot(a, b)) * 180 / M_PI;
}

TEST(PointRules, OffCentreLiesOnTheShortEdgesBisectorAndMakesAGoodTriangle) {
  RefineOptions opt;
  opt.quality = true;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double theta : {20.7, 30.0, 34.0}) {
    opt.min_angle_deg = theta;
    const double off = rule_params(opt).off_constant;
    EXPECT_NEAR(off, 0.475 / std::tan(theta * M_PI / 360), 1e-12);
    int chosen = 0;
    for (int k = 0; k < 20000; ++k) {
      Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)}, c{u(rng), u(rng)};
      if (area2(a, b, c) < 0) std::swap(b, c);
      if (area2(a, b, c) < 1e-3) continue;
      const Vec2 cc = circumcenter(a, b, c);
      EXPECT_TRUE(steiner_point(a, b, c, 0.0) == cc);  // off 0: the paper's circumcentre
      const Vec2 s = steiner_point(a, b, c, off);
      if (s == cc) continue;
      ++chosen;
      // The shortest edge pq: s is on its bisector, at off |pq| from the midpoint, on the side of the third vertex.
      const double ab = dist2(a, b), bc = dist2(b, c), ca = dist2(c, a);
      Vec2 p = a, q = b, r = c;
      if (!(ab < ca && ab < bc)) {
        if (ca < bc) p = c, q = a, r = b;
        else p = b, q = c, r = a;
      }
      const Vec2 mid = (p + q) * 0.5;
      const double len = std::sqrt(dist2(p, q));
      EXPECT_NEAR(dist2(s, p), dist2(s, q), 1e-9 * dist2(p, q));
      EXPECT_NEAR(std::sqrt(dist2(s, mid)), off * len, 1e-9 * len);
      EXPECT_GT(area2(p, q, s) * area2(p, q, r), 0);
      // Nearer to the edge than the circumcentre, and the new triangle (p, q, s) meets the bound.
      EXPECT_LT(dist2(s, p), dist2(cc, p));
      EXPECT_GE(angle_at(s, p, q), theta);
    }
    EXPECT_GT(chosen, 1000) << "the off-centre should replace the circumcentre for many random triangles";
  }
}

TEST(PointRules, DiametralLensIsTheAngleAtThePoint) {
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = 30;
  const double lens = rule_params(opt).lens;  // apex angle >= 120 degrees
  opt.diametral_lenses = false;
  EXPECT_EQ(rule_params(opt).lens, 0.0);
  const Vec2 a{-1, 0}, b{1, 0};
  for (double apex : {91.0, 110.0, 119.9, 120.1, 150.0, 179.0}) {
    const Vec2 p{0, 1 / std::tan(apex * M_PI / 360)};  // sees (a, b) at `apex` degrees
    EXPECT_TRUE(encroaches(a, b, p, 0.0)) << apex;       // inside the diametral circle
    EXPECT_EQ(encroaches(a, b, p, lens), apex >= 120) << apex;
  }
  EXPECT_FALSE(encroaches(a, b, Vec2{0, 1.01}, 0.0));  // outside the circle
}

Pslg asset(const std::string& name) {
  Pslg p = read_pslg(std::string(GDMR_ASSETS_DIR) + "/" + name + ".poly");
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  return p;
}

struct Outcome {
  RefineReport report;
  CheckReport check;
  uint64_t triangles = 0;
  std::vector<Vec2> points;        // the refined mesh, to compare backends bit for bit
  std::vector<uint32_t> tri_v;
};

// With check_angle off, the checker checks everything but the angle bound (a run stopped before it).
Outcome refine_asset(const std::string& backend, const std::string& name, double q, bool off_centres = true,
                     bool check_angle = true, bool graded_order = true) {
  const Pslg p = asset(name);
  InitialTriangulation init = triangulate(p, {});
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = q;
  opt.off_centres = off_centres;
  opt.graded_order = graded_order;
  Outcome o;
  o.report = refine_on(backend, init.mesh, opt);
  CheckOptions c = converged_checks(p, init, opt);
  if (!check_angle) c.min_angle_deg = -1;
  o.check = check_mesh(init.mesh, c);
  o.triangles = init.mesh.num_triangles();
  o.points = init.mesh.points;
  o.tri_v = init.mesh.tri_v;
  return o;
}

// Triangle 1.6's counts for the same switches (../shared/data/triangle_reference.csv). With off-centres and the
// graded order (shortest edge first, points spaced two triangles apart: docs/CLI.md) gdmr's meshes are within 10%
// of Triangle's on every row below; with the worst-first order they were up to 4.6 times as large at -q34
// (docs/BENCHMARKS.md has every asset).
TEST(PointRules, GradedOffCentresMakeMeshesTheSizeOfTriangles) {
  struct Row {
    const char* name;
    double q;
    uint64_t triangle;  // Triangle 1.6
  };
  for (const Row& r : {Row{"lake_superior", 30, 1630}, Row{"lake_superior", 33, 2074}, Row{"lake_superior", 34, 2466},
                       Row{"airfoil", 30, 662}, Row{"airfoil", 34, 978}, Row{"africa", 34, 2458},
                       Row{"guitar", 33, 877}, Row{"key", 34, 123}}) {
    SCOPED_TRACE(std::string(r.name) + " -q" + std::to_string(r.q));
    const Outcome graded = refine_asset("cpu", r.name, r.q);
    const Outcome worst = refine_asset("cpu", r.name, r.q, true, true, false);
    EXPECT_TRUE(graded.check.ok) << graded.check.summary();
    EXPECT_TRUE(worst.check.ok) << worst.check.summary();
    EXPECT_LE(double(graded.triangles), 1.1 * double(r.triangle));
    if (r.q >= 33) EXPECT_LT(graded.triangles, worst.triangles);
    std::printf("[ point rules ] %-14s -q%g: graded %llu, worst first %llu, Triangle 1.6 %llu\n", r.name, r.q,
                static_cast<unsigned long long>(graded.triangles), static_cast<unsigned long long>(worst.triangles),
                static_cast<unsigned long long>(r.triangle));
  }
}

// Off-centres against the seed paper's circumcentres, both in the worst-first order of the paper.
TEST(PointRules, OffCentresMakeSmallerMeshesThanCircumcentres) {
  for (const char* name : {"lake_superior", "airfoil", "guitar"}) {
    SCOPED_TRACE(name);
    const Outcome off = refine_asset("cpu", name, 30, true, true, false);
    const Outcome cc = refine_asset("cpu", name, 30, false, true, false);
    EXPECT_TRUE(off.check.ok) << off.check.summary();
    EXPECT_TRUE(cc.check.ok) << cc.check.summary();
    EXPECT_LT(off.triangles, cc.triangles);
  }
}

class PointRulesOnBackends : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { GDMR_SKIP_IF_UNAVAILABLE(GetParam()); }
};

// -q34, where circumcentres ran without end on four of these, ends with the bound met (the checker's verdict).
TEST_P(PointRulesOnBackends, Q34EndsWithTheBound) {
  for (const char* name : {"lake_superior_coarse", "airfoil", "guitar", "key", "square_holes"}) {
    SCOPED_TRACE(name);
    const Outcome o = refine_asset(GetParam(), name, 34);
    EXPECT_EQ(o.report.stop, StopReason::kConverged) << o.report.stop_message;
    EXPECT_EQ(o.report.final.poor, 0u);
    EXPECT_TRUE(o.check.ok) << o.check.summary();
    if (GetParam() != "cpu") EXPECT_EQ(o.triangles, refine_asset("cpu", name, 34).triangles);
  }
}

// Every backend makes the reference's mesh, bit for bit, in both orders: guitar's first iterations have cavities
// past GDMR_MAX_FOOTPRINT (a fan of long skinny triangles), which every backend bounds alike.
TEST_P(PointRulesOnBackends, MeshesAreBitIdenticalToTheReferenceInBothOrders) {
  if (GetParam() == "cpu") GTEST_SKIP() << "the reference itself";
  for (const char* name : {"guitar", "africa_coarse"})
    for (double q : {20.7, 33.0})
      for (bool graded : {true, false}) {
        SCOPED_TRACE(std::string(name) + " -q" + std::to_string(q) + (graded ? " graded" : " worst first"));
        const Outcome gpu = refine_asset(GetParam(), name, q, true, true, graded);
        const Outcome ref = refine_asset("cpu", name, q, true, true, graded);
        EXPECT_TRUE(gpu.check.ok) << gpu.check.summary();
        EXPECT_EQ(gpu.report.iterations, ref.report.iterations);
        EXPECT_TRUE(gpu.points == ref.points) << gpu.points.size() << " vs " << ref.points.size() << " vertices";
        EXPECT_TRUE(gpu.tri_v == ref.tri_v);
      }
}

// -q36 is beyond what these inputs allow (Triangle 1.6 does not finish either): the run stops by itself.
TEST_P(PointRulesOnBackends, AnUnreachableBoundStopsAsNotConverging) {
  const Outcome o = refine_asset(GetParam(), "africa_coarse", 36, true, false);
  EXPECT_EQ(o.report.stop, StopReason::kNotConverging);
  EXPECT_NE(o.report.stop_message.find("not converging"), std::string::npos) << o.report.stop_message;
  EXPECT_GT(o.report.final.poor, 0u);
  EXPECT_FALSE(meets_bounds(o.report));
  // Bounded: at most 16-fold the best point or 65536 beyond it, plus the last iteration's growth.
  EXPECT_LT(o.triangles, 400000u);
  // The mesh so far is still a valid constrained Delaunay mesh of the input (the angle bound aside).
  EXPECT_TRUE(o.check.ok) << o.check.summary();
}

INSTANTIATE_TEST_SUITE_P(Backends, PointRulesOnBackends, ::testing::ValuesIn(test_backends()), backend_param_name);

TEST(ConvergenceWatch, FiresOnGrowthWithoutFewerPoorTrianglesButNotOnAreaRefinement) {
  using W = ConvergenceWatch;
  {  // quality refinement that stagnates: poor stays at 100 while the mesh grows 16-fold past the floor
    W w(10000);
    uint64_t t = 10000;
    bool fired = false;
    for (int i = 0; i < 10 && !fired; ++i) {
      t *= 2;
      fired = w.observe({false, 100 + uint64_t(i), 0, t}).has_value();
      if (fired) EXPECT_GE(t, 16u * 10000);
    }
    EXPECT_TRUE(fired);
  }
  {  // the same growth while triangles are still too large (area refinement): never
    W w(10000);
    uint64_t t = 10000;
    for (int i = 0; i < 12; ++i) {
      t *= 2;
      EXPECT_FALSE(w.observe({false, t / 2, t / 4, t}).has_value());
    }
  }
  {  // poor triangles becoming fewer: converging, never
    W w(10000);
    uint64_t t = 10000, poor = 1'000'000;
    for (int i = 0; i < 12; ++i) {
      t *= 2;
      poor = poor * 3 / 4;
      EXPECT_FALSE(w.observe({false, poor, 0, t}).has_value());
    }
  }
  {  // small meshes stay below the floor however they grow
    W w(10);
    EXPECT_FALSE(w.observe({false, 5, 0, 60000}).has_value());
  }
  {  // segment splits feeding themselves: 64-fold within one run of segment-phase iterations
    W w(2000);
    uint64_t t = 2000;
    bool fired = false;
    for (int i = 0; i < 10 && !fired; ++i) fired = w.observe({true, 0, 0, t *= 2}).has_value();
    EXPECT_TRUE(fired);
    EXPECT_GE(t, 64u * 2000);
  }
}

}  // namespace
}  // namespace gdmr
