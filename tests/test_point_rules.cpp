// The Steiner point rules of issue 14 (core/rules_math.h, refine/rule_params.h, refine/convergence_watch.h):
//  * the off-centre: where it is chosen, on the shortest edge's bisector, on the triangle's side, at off |pq| from
//    the midpoint, and the triangle it makes with that edge meets the angle bound; the circumcentre otherwise;
//  * the diametral lens: encroachment exactly when the angle at the point is at least 180 - 2 theta;
//  * on the assets: off-centres meet the bounds with fewer triangles than circumcentres; in the graded order
//    (shortest edge first, points spaced) within 10% of Triangle 1.6's counts (../shared/data/triangle_reference.csv)
//    and below the worst-first order's; -q34 ends with the bound on every backend; every backend's mesh is the
//    reference's, bit for bit, in both orders;
//  * the star search above 34 degrees (rules_math.h): its candidates sample the selection region around the
//    off-centre, it is on only above Triangle's range, -q35 ends with the bound where off-centres alone run on, and
//    every backend picks the reference's points, bit for bit;
//  * the non-convergence stop: a bound no rule reaches (-q40) ends with kNotConverging, bounded in size.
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

// The star search's candidates (rules_math.h star_candidate): GDMR_STAR_HEIGHTS heights on the shortest edge's
// bisector from the off-centre's down to 7/8 |pq|, each shifted by 0, +-1/8 and +-1/4 |pq| along pq;
// candidate GDMR_STAR_SHIFTS is the off-centre itself.
TEST(PointRules, StarCandidatesSampleTheSelectionRegionAroundTheOffCentre) {
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = 35;
  const double off = rule_params(opt).off_constant;
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> u(-1, 1);
  int tried = 0;
  for (int k = 0; k < 5000; ++k) {
    Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)}, c{u(rng), u(rng)};
    if (area2(a, b, c) < 0) std::swap(b, c);
    if (area2(a, b, c) < 1e-3) continue;
    const Vec2 base = steiner_point(a, b, c, off);
    if (base == circumcenter(a, b, c)) continue;  // the search starts from an off-centre
    ++tried;
    const double ab = dist2(a, b), bc = dist2(b, c), ca = dist2(c, a);
    Vec2 p = a, q = b;
    if (!(ab < ca && ab < bc)) {
      if (ca < bc) p = c, q = a;
      else p = b, q = c;
    }
    const double len = std::sqrt(dist2(p, q));
    const Vec2 mid = (p + q) * 0.5, along = (q - p) * (1.0 / len), normal{-along.y, along.x};
    const double h0 = dot(base - mid, normal);
    EXPECT_NEAR(dot(star_candidate(a, b, c, base, GDMR_STAR_SHIFTS) - base, along), 0.0, 1e-12);
    for (int n = 0; n < GDMR_STAR_CANDIDATES; ++n) {
      const Vec2 x = star_candidate(a, b, c, base, n);
      const int i = n / (2 * GDMR_STAR_SHIFTS + 1), j = n % (2 * GDMR_STAR_SHIFTS + 1) - GDMR_STAR_SHIFTS;
      const double h = dot(x - mid, normal), s = dot(x - mid, along);
      EXPECT_NEAR(h, h0 - (h0 - 0.875 * len) * i / (GDMR_STAR_HEIGHTS - 1), 1e-9 * len);
      EXPECT_NEAR(s, 0.125 * len * j, 1e-9 * len);
      // On the bisector no new edge to p or q is shorter than pq; shifted, at least 0.9 |pq| (the scores see it).
      EXPECT_GE(std::sqrt(std::min(dist2(x, p), dist2(x, q))), (j == 0 ? 0.999 : 0.9) * len);
    }
  }
  EXPECT_GT(tried, 1000);
}

// The star scores: the fewest poor star triangles win; then the scale, the shortest new edge (or the shortest edge
// of a poor star triangle) over the poor triangle's shortest edge, capped at 1; then the smaller worst ratio.
TEST(PointRules, StarScoresPreferTheKeptScaleThenTheBetterShape) {
  const double bound2 = 1.0 / (4.0 * std::pow(std::sin(35 * M_PI / 180), 2));
  const Vec2 u{0, 0}, v{1, 0};
  StarScore good = star_edge(star_begin(), u, v, Vec2{0.5, 0.9}, bound2);  // near-equilateral, new edges ~1.03
  EXPECT_EQ(good.ok, 1);
  EXPECT_LE(good.worst, bound2);
  EXPECT_TRUE(star_good(good, bound2, 1.0));
  EXPECT_FALSE(star_good(good, bound2, 1.2));  // new edges shorter than a 1.2 shortest edge: the scale shrinks
  const StarScore flat = star_edge(star_begin(), u, v, Vec2{0.5, 0.2}, bound2);  // poor, new edges ~0.54
  EXPECT_GT(flat.worst, bound2);
  EXPECT_EQ(flat.poor, 1);
  EXPECT_EQ(good.poor, 0);
  EXPECT_NEAR(flat.scale2, 0.29, 1e-12);
  EXPECT_TRUE(star_better(good, flat, 1.0));
  EXPECT_FALSE(star_better(flat, good, 1.0));
  const StarScore inside_out = star_edge(star_begin(), v, u, Vec2{0.5, 0.9}, bound2);  // clockwise
  EXPECT_EQ(inside_out.ok, 0);
  // A star with no poor triangle beats one with a poor triangle even at a smaller scale.
  const StarScore small_good = star_edge(star_begin(), u, v, Vec2{0.5, 0.9}, bound2);
  const StarScore two = star_edge(star_edge(star_begin(), u, v, Vec2{0.5, 0.9}, bound2), Vec2{1, 0}, Vec2{3, 0.1},
                                  Vec2{0.5, 0.9}, bound2);  // the second triangle is a sliver
  EXPECT_EQ(two.poor, 1);
  EXPECT_TRUE(star_better(small_good, two, 0.5));
  EXPECT_FALSE(star_better(two, small_good, 0.5));
  // Equal (capped) scales: the better shape wins.
  const StarScore taller = star_edge(star_begin(), u, v, Vec2{0.5, 1.3}, bound2);
  EXPECT_TRUE(star_better(good, taller, 1.0));
}

// On only above 34 degrees (Triangle's off-centres end up to there, and the meshes below keep Triangle's sizes),
// and only with off-centres; --no-star-search turns it off.
TEST(PointRules, StarSearchIsOnOnlyAboveTrianglesRange) {
  RefineOptions opt;
  opt.quality = true;
  for (double q : {20.7, 30.0, 34.0}) {
    opt.min_angle_deg = q;
    EXPECT_FALSE(rule_params(opt).star_search) << q;
  }
  opt.min_angle_deg = 34.5;
  EXPECT_TRUE(rule_params(opt).star_search);
  opt.star_search = false;
  EXPECT_FALSE(rule_params(opt).star_search);
  opt.star_search = true;
  opt.off_centres = false;
  EXPECT_FALSE(rule_params(opt).star_search);
  opt.off_centres = true;
  opt.quality = false;
  EXPECT_FALSE(rule_params(opt).star_search);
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

struct Outcome {
  RefineReport report;
  CheckReport check;
  uint64_t triangles = 0;
  std::vector<Vec2> points;        // the refined mesh, to compare backends bit for bit
  std::vector<uint32_t> tri_v;
};

// With check_angle off, the checker checks everything but the angle bound (a run stopped before it).
Outcome refine_asset(const std::string& backend, const std::string& name, double q, bool off_centres = true,
                     bool check_angle = true, bool graded_order = true, bool star_search = true) {
  const Pslg p = read_asset(name);
  InitialTriangulation init = triangulate(p, {});
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = q;
  opt.off_centres = off_centres;
  opt.graded_order = graded_order;
  opt.star_search = star_search;
  Outcome o;
  o.report = refine_on(backend, init.mesh, opt);
  CheckOptions c = converged_checks(p, init, opt);
  if (!check_angle) c.min_angle_deg = -1;
  o.check = check_mesh(init.mesh, c);
  o.triangles = init.mesh.num_triangles();
  o.points.assign(init.mesh.points.begin(), init.mesh.points.end());
  o.tri_v.assign(init.mesh.tri_v.begin(), init.mesh.tri_v.end());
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

// -q35 and -q36: off-centres alone run on without end on these (the non-convergence stop ends them; Triangle 1.6
// does not finish -q36 on them either); with the star search they end with the bound met, the checker's verdict,
// and at -q35 with no more triangles than Triangle's (docs/BENCHMARKS.md has every asset and bound).
TEST(PointRules, StarSearchEndsWhereOffCentresRunOn) {
  struct Row {
    const char* name;
    double q;
    uint64_t triangle;  // Triangle 1.6's count, 0 where it does not finish
  };
  for (const Row& r : {Row{"airfoil", 35, 3621}, Row{"lake_superior", 35, 3636}, Row{"small_angles", 35, 530},
                       Row{"airfoil", 36, 0}, Row{"africa_coarse", 36, 0}}) {
    SCOPED_TRACE(std::string(r.name) + " -q" + std::to_string(r.q));
    const Outcome plain = refine_asset("cpu", r.name, r.q, true, false, true, false);
    EXPECT_EQ(plain.report.stop, StopReason::kNotConverging) << plain.report.stop_message;
    const Outcome star = refine_asset("cpu", r.name, r.q);
    EXPECT_EQ(star.report.stop, StopReason::kConverged) << star.report.stop_message;
    EXPECT_EQ(star.report.final.poor, 0u);
    EXPECT_TRUE(star.check.ok) << star.check.summary();
    if (r.triangle) EXPECT_LE(star.triangles, r.triangle);
    std::printf("[ point rules ] %-14s -q%g: star search %llu triangles in %llu iterations\n", r.name, r.q,
                static_cast<unsigned long long>(star.triangles), static_cast<unsigned long long>(star.report.iterations));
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

// -q35 and -q37 with the star search end with the bound on every backend, with the reference's mesh bit for bit
// (each candidate's cavity and star are the same decisions in C++, GLSL and CUDA).
TEST_P(PointRulesOnBackends, Q35AndQ37EndWithTheBoundAndTheReferenceMesh) {
  for (const char* name : {"key", "plate_with_hole", "airfoil", "guitar", "small_angles"})
    for (double q : {35.0, 37.0}) {
      SCOPED_TRACE(std::string(name) + " -q" + std::to_string(q));
      const Outcome o = refine_asset(GetParam(), name, q);
      EXPECT_EQ(o.report.stop, StopReason::kConverged) << o.report.stop_message;
      EXPECT_TRUE(o.check.ok) << o.check.summary();
      if (GetParam() == "cpu") continue;
      const Outcome ref = refine_asset("cpu", name, q);
      EXPECT_EQ(o.report.iterations, ref.report.iterations);
      EXPECT_TRUE(o.points == ref.points) << o.points.size() << " vs " << ref.points.size() << " vertices";
      EXPECT_TRUE(o.tri_v == ref.tri_v);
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

// -q40 is beyond what this input allows with any rule here (the star search ends up to -q37 on every shared asset;
// Triangle 1.6 stops ending at -q35-36): the run stops by itself.
TEST_P(PointRulesOnBackends, AnUnreachableBoundStopsAsNotConverging) {
  const Outcome o = refine_asset(GetParam(), "africa_coarse", 40, true, false);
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
