// Random PSLGs (tests/random_pslg.h) through the whole pipeline: validate, triangulate, refine at random angle and
// area bounds, and check every result with the independent checker. Also: inputs with a small angle (two segments
// meeting at 5-20 degrees) must still terminate, with the unavoidable skinny triangles counted as exempt.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "backend_params.h"
#include "check/checker.h"
#include "io/pslg_validate.h"
#include "random_pslg.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

// A failing run must fail, not hang: far above anything these inputs need.
constexpr int64_t kSafetySteiner = 2'000'000;
constexpr int64_t kSafetyIterations = 20'000;

// The generator's own contract, tested with code other than its own: validate_pslg must accept every PSLG without
// a single repair, and the triangulated domain must have the area the generator meant.
TEST(RandomPslgGenerator, ProducesValidInputs) {
  int with_holes = 0, with_chords = 0, with_free = 0, small_angles = 0;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    const RandomPslg r = random_pslg(seed);
    SCOPED_TRACE(r.describe());
    Pslg p = r.pslg;
    std::vector<std::string> warnings;
    ASSERT_NO_THROW(validate_pslg(p, warnings));
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ASSERT_EQ(p.points.size(), r.pslg.points.size());
    ASSERT_EQ(p.segments.size(), r.pslg.segments.size());
    // Every pair of segments, independently of how the builder got there.
    const auto& pts = r.pslg.points;
    for (size_t i = 0; i < p.segments.size(); ++i)
      for (size_t j = i + 1; j < p.segments.size(); ++j)
        ASSERT_FALSE(rpslg::segments_conflict(pts, p.segments[i].a, p.segments[i].b, p.segments[j].a,
                                              p.segments[j].b))
            << "segments " << i << " and " << j;
    InitialTriangulation init;
    ASSERT_NO_THROW(init = triangulate(r.pslg, {}));
    EXPECT_TRUE(init.warnings.empty()) << init.warnings.front();
    EXPECT_NEAR(init.domain_area, r.area_estimate, 1e-9 * r.area_estimate);
    with_holes += r.holes > 0;
    with_chords += r.chords > 0;
    with_free += r.free_points > 0;
    small_angles += r.min_input_angle_deg < 20;
  }
  // The generator covers what it promises, not just the empty polygon.
  EXPECT_GT(with_holes, 150);
  EXPECT_GT(with_chords, 150);
  EXPECT_GT(with_free, 100);
  EXPECT_GT(small_angles, 30);
}

TEST(RandomPslgGenerator, SameSeedSamePslg) {
  for (uint64_t seed : {0u, 7u, 123u}) {
    const RandomPslg a = random_pslg(seed), b = random_pslg(seed);
    ASSERT_EQ(a.pslg.points.size(), b.pslg.points.size());
    for (size_t i = 0; i < a.pslg.points.size(); ++i) ASSERT_TRUE(a.pslg.points[i] == b.pslg.points[i]);
    ASSERT_EQ(a.pslg.segments.size(), b.pslg.segments.size());
  }
  EXPECT_FALSE(random_pslg(1).pslg.points[0] == random_pslg(2).pslg.points[0]);
}

TEST(RandomPslgGenerator, SmallAngleVIsThere) {
  RandomPslgOptions o;
  o.small_angle_v = true;
  for (uint64_t seed = 0; seed < 50; ++seed) {
    const RandomPslg r = random_pslg(seed, o);
    SCOPED_TRACE(r.describe());
    EXPECT_GE(r.v_angle_deg, 5 - 1e-6);
    EXPECT_LE(r.v_angle_deg, 20 + 1e-6);
    EXPECT_LE(r.min_input_angle_deg, r.v_angle_deg + 1e-9);
    Pslg p = r.pslg;
    std::vector<std::string> warnings;
    ASSERT_NO_THROW(validate_pslg(p, warnings));
    EXPECT_TRUE(warnings.empty());
  }
}

TEST(RandomPslgGenerator, AngleFloorHolds) {
  RandomPslgOptions o;
  o.min_input_angle_deg = 60;
  int chords = 0, holes = 0;
  for (uint64_t seed = 0; seed < 100; ++seed) {
    const RandomPslg r = random_pslg(seed, o);
    EXPECT_GE(rpslg::min_input_angle(r.pslg), 60) << r.describe();
    chords += r.chords;
    holes += r.holes;
  }
  EXPECT_GT(chords, 100);  // the floor still leaves room for chords and holes
  EXPECT_GT(holes, 100);
}

class RandomRefine : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { GDMR_SKIP_IF_UNAVAILABLE(GetParam()); }
};

struct RunResult {
  RefineReport report;
  CheckReport check;
  uint32_t triangles = 0;
};

// Triangulates and refines r.pslg, checks the result as a converged run must be, and returns what was seen.
RunResult refine_and_check(const std::string& backend, const RandomPslg& r, RefineOptions opt) {
  RunResult out;
  InitialTriangulation init = triangulate(r.pslg, {});
  opt.max_steiner = kSafetySteiner;
  opt.max_iterations = kSafetyIterations;
  out.report = refine_on(backend, init.mesh, opt);
  out.triangles = init.mesh.num_triangles();
  EXPECT_EQ(out.report.stop, StopReason::kConverged) << out.report.stop_message;
  // Converged means no poor triangle is left, not merely that no candidate could be placed.
  EXPECT_EQ(out.report.final.poor, 0u) << "converged with poor triangles left (worst ratio "
                                       << out.report.final.worst_ratio << ")";
  out.check = check_mesh(init.mesh, converged_checks(r.pslg, init, opt));
  EXPECT_TRUE(out.check.ok) << out.check.num_errors << " errors:\n" << out.check.summary();
  // At convergence the only triangles below the bound are exempt ones, so the refiner's exemption rule and the
  // checker's (written independently) must count the same triangles.
  EXPECT_EQ(out.report.exempt_triangles, out.check.exempt_triangles);
  // Exemptions exist only next to input angles below shell_angle_deg: without one, every triangle meets the bound.
  if (opt.quality && r.min_input_angle_deg >= opt.shell_angle_deg) {
    EXPECT_EQ(out.report.exempt_triangles, 0u);
    EXPECT_EQ(out.check.exempt_triangles, 0u);
  }
  return out;
}

// >= 200 random PSLGs at -q25 .. -q33, three in four with a random area bound (from 30 to 3000 times smaller than
// the domain).
TEST_P(RandomRefine, QualityAndAreaBounds) {
  const auto t0 = std::chrono::steady_clock::now();
  uint64_t total_triangles = 0, total_exempt = 0, max_triangles = 0;
  int exempt_runs = 0;
  for (uint64_t seed = 0; seed < 240; ++seed) {
    const RandomPslg r = random_pslg(seed);
    rpslg::Rng rng(seed ^ 0xA5A5A5A5ull);
    RefineOptions opt;
    opt.quality = true;
    opt.min_angle_deg = 25 + static_cast<double>(seed % 9);
    if (seed % 4 != 0) opt.max_area = r.area_estimate / std::exp(rng.uniform(std::log(30.0), std::log(3000.0)));
    SCOPED_TRACE(r.describe() + ", -q" + std::to_string(opt.min_angle_deg) + " -a" + std::to_string(opt.max_area));
    const RunResult res = refine_and_check(GetParam(), r, opt);
    if (HasFailure()) {
      ADD_FAILURE() << "stopping at the first failing seed";
      break;
    }
    total_triangles += res.triangles;
    max_triangles = std::max<uint64_t>(max_triangles, res.triangles);
    total_exempt += res.check.exempt_triangles;
    exempt_runs += res.check.exempt_triangles > 0;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ random   ] 240 PSLGs: %llu triangles (largest %llu), %llu exempt in %d runs, %.2f s\n",
              static_cast<unsigned long long>(total_triangles), static_cast<unsigned long long>(max_triangles),
              static_cast<unsigned long long>(total_exempt), exempt_runs, secs);
}

// Two segments at 5-20 degrees: Ruppert's algorithm cannot fix the wedge between them, so termination rests on
// concentric shells plus the exemption. Every run must converge, and the wedge leaves at least one exempt triangle
// whenever the bound is above the V's angle.
TEST_P(RandomRefine, SmallInputAnglesTerminate) {
  RandomPslgOptions o;
  o.small_angle_v = true;
  o.max_chords = 4;
  const double bounds[] = {20.7, 25, 30, 33};
  uint64_t total_exempt = 0, total_triangles = 0;
  for (uint64_t seed = 0; seed < 60; ++seed) {
    const RandomPslg r = random_pslg(1000 + seed, o);
    RefineOptions opt;
    opt.quality = true;
    opt.min_angle_deg = bounds[seed % 4];
    if (seed % 3 == 0) opt.max_area = r.area_estimate / 500;
    SCOPED_TRACE(r.describe() + ", -q" + std::to_string(opt.min_angle_deg) + " -a" + std::to_string(opt.max_area));
    const RunResult res = refine_and_check(GetParam(), r, opt);
    if (HasFailure()) {
      ADD_FAILURE() << "stopping at the first failing seed";
      break;
    }
    if (r.v_angle_deg < opt.min_angle_deg) {
      EXPECT_GE(res.check.exempt_triangles, 1u);
      EXPECT_GE(res.report.exempt_triangles, 1u);
    }
    total_exempt += res.check.exempt_triangles;
    total_triangles += res.triangles;
  }
  std::printf("[ small ang] 60 PSLGs with a 5-20 deg V: %llu triangles, %llu exempt\n",
              static_cast<unsigned long long>(total_triangles), static_cast<unsigned long long>(total_exempt));
}

// No two segments meet below 60 degrees: then -q33 must be met everywhere, with nothing exempt (refine_and_check
// asserts that), also next to the interior chords.
TEST_P(RandomRefine, WideAnglesNeedNoExemption) {
  RandomPslgOptions o;
  o.min_input_angle_deg = 60;
  uint64_t total_triangles = 0;
  for (uint64_t seed = 2000; seed < 2060; ++seed) {
    const RandomPslg r = random_pslg(seed, o);
    RefineOptions opt;
    opt.quality = true;
    opt.min_angle_deg = 33;
    if (seed % 2) opt.max_area = r.area_estimate / 300;
    SCOPED_TRACE(r.describe() + ", -q33 -a" + std::to_string(opt.max_area));
    total_triangles += refine_and_check(GetParam(), r, opt).triangles;
    if (HasFailure()) break;
  }
  std::printf("[ wide ang ] 60 PSLGs without angles below 60 deg at -q33: %llu triangles\n",
              static_cast<unsigned long long>(total_triangles));
}

// Without an angle bound the area bound alone drives refinement (and the angle classification must stay off).
TEST_P(RandomRefine, AreaOnly) {
  for (uint64_t seed = 500; seed < 540; ++seed) {
    const RandomPslg r = random_pslg(seed);
    RefineOptions opt;
    opt.quality = false;
    opt.max_area = r.area_estimate / 400;
    SCOPED_TRACE(r.describe() + ", -a" + std::to_string(opt.max_area));
    const RunResult res = refine_and_check(GetParam(), r, opt);
    EXPECT_LE(res.check.max_area_found, opt.max_area * (1 + 1e-12));
    if (HasFailure()) break;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, RandomRefine, ::testing::ValuesIn(test_backends()), backend_param_name);

}  // namespace
}  // namespace gdmr
