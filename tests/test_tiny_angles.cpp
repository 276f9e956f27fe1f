// Input angles far below 1 degree (issue 14): a slit ending a few millionths from another segment, two segments
// sharing a vertex at 0.1 / 0.01 / 0.001 degrees, a fan of five segments 0.001 degrees apart, a vertex 1e-6 from a
// segment. Generated here, so the geometry is exact in the source. On every backend, at -q30 and -q33, refinement
// must converge (no non-convergence stop, no cap) with the checker passing on the angle bound, exempt triangles
// only where two segments meet below 60 degrees, and the GPU meshes must be the serial reference's, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "backend_params.h"
#include "degenerate_pslg.h"
#include "check/checker.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

using degenerate::square_with;

struct TinyCase {
  std::string name;
  Pslg pslg;
};

std::vector<TinyCase> tiny_cases() {
  std::vector<TinyCase> c;
  c.push_back({"slit_1e-6_from_segment", square_with({{0.5, 0.9}, {0.5, 1e-6}}, {{4, 5}})});
  c.push_back({"vertex_1e-6_from_segment", square_with({{0.3, 0.6}, {0.6, 1e-6}}, {{4, 5}})});
  for (double deg : {0.1, 0.01, 0.001}) {
    const double a = deg * M_PI / 180;
    c.push_back({"vee_" + std::to_string(deg),
                 square_with({{0.2, 0.5}, {0.9, 0.5}, {0.2 + 0.7 * std::cos(a), 0.5 + 0.7 * std::sin(a)}}, {{4, 5}, {4, 6}})});
  }
  const double a = 0.001 * M_PI / 180;
  std::vector<Vec2> fan = {{0.1, 0.5}};
  std::vector<std::pair<uint32_t, uint32_t>> spokes;
  for (int k = 0; k < 5; ++k) {
    fan.push_back({0.1 + 0.8 * std::cos(k * a), 0.5 + 0.8 * std::sin(k * a)});
    spokes.push_back({4, static_cast<uint32_t>(5 + k)});
  }
  c.push_back({"fan_0.001", square_with(fan, spokes)});
  return c;
}

struct TinyRun {
  Mesh mesh;
  RefineReport report;
  CheckReport check;
};

TinyRun refine_case(const std::string& backend, Pslg p, double bound) {
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  InitialTriangulation init = triangulate(p, {});
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = bound;
  opt.max_steiner = 2'000'000;  // safety only: the non-convergence stop ends a runaway well before
  TinyRun r;
  r.report = refine_on(backend, init.mesh, opt);
  CheckOptions c = converged_checks(p, init, opt);
  r.check = check_mesh(init.mesh, c);
  r.mesh = std::move(init.mesh);
  return r;
}

class TinyAngles : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { GDMR_SKIP_IF_UNAVAILABLE(GetParam()); }
};

TEST_P(TinyAngles, TerminateWithTheBoundAndTheExemptionOnEveryBackend) {
  for (const TinyCase& tc : tiny_cases())
    for (const double bound : {30.0, 33.0}) {
      SCOPED_TRACE(tc.name + " -q" + std::to_string(bound));
      const TinyRun r = refine_case(GetParam(), tc.pslg, bound);
      EXPECT_EQ(r.report.stop, StopReason::kConverged) << r.report.stop_message;
      EXPECT_EQ(r.report.final.poor, 0u);
      EXPECT_TRUE(r.check.ok) << r.check.summary();
      EXPECT_EQ(r.report.exempt_triangles, r.check.exempt_triangles);
      // Features 1e-6 across need grading, not a flood: a few thousand triangles.
      EXPECT_LT(r.mesh.num_triangles(), 20000u);
      if (GetParam() != "cpu") {
        const TinyRun ref = refine_case("cpu", tc.pslg, bound);
        EXPECT_EQ(r.mesh.points.size(), ref.mesh.points.size());
        EXPECT_TRUE(r.mesh.points.size() == ref.mesh.points.size() &&
                    std::equal(r.mesh.points.begin(), r.mesh.points.end(), ref.mesh.points.begin(),
                               [](Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }));
        EXPECT_EQ(r.mesh.tri_v, ref.mesh.tri_v);
        EXPECT_EQ(r.mesh.tri_n, ref.mesh.tri_n);
        EXPECT_EQ(r.report.iterations, ref.report.iterations);
      }
    }
}

INSTANTIATE_TEST_SUITE_P(Backends, TinyAngles, ::testing::ValuesIn(test_backends()), backend_param_name);

}  // namespace
}  // namespace gdmr
