// Input angles down to 1 degree and clusters of segments 1-5 degrees apart at one vertex (tests/data/small_angles,
// made by make_small_angles.py): refinement at -q30 and -q33 must end on every backend, and the guarantee
// docs/CLI.md ("Small input angles") states must hold:
//  * every triangle below the angle bound is exempt: its shortest edge joins two segments that meet below 60
//    degrees, at the same distance from their shared vertex (the checker re-derives this on its own);
//  * away from small input angles nothing is exempt: a triangle with no vertex within the reach of such an angle
//    (the length of the longer of its two segments, from their shared vertex) meets the bound.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "backend_params.h"
#include "check/checker.h"
#include "core/geometry.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

const std::string kDir = std::string(GDMR_TEST_DATA_DIR) + "/small_angles/";

// A disc around the shared vertex of two segments meeting below 60 degrees, as far as the longer one reaches.
struct SmallAngleZone {
  Vec2 apex;
  double reach = 0;
  double angle_deg = 0;
};

std::vector<SmallAngleZone> small_angle_zones(const Pslg& p) {
  std::vector<SmallAngleZone> zones;
  for (uint32_t v = 0; v < p.points.size(); ++v) {
    std::vector<uint32_t> far;
    for (const Segment& s : p.segments)
      if (s.a == v || s.b == v) far.push_back(s.a == v ? s.b : s.a);
    for (size_t i = 0; i < far.size(); ++i)
      for (size_t j = i + 1; j < far.size(); ++j) {
        const Vec2 a = p.points[far[i]] - p.points[v], b = p.points[far[j]] - p.points[v];
        const double deg = std::atan2(std::fabs(cross(a, b)), dot(a, b)) * 180 / M_PI;
        if (deg >= 60) continue;
        zones.push_back({p.points[v], std::sqrt(std::max(dot(a, a), dot(b, b))), deg});
      }
  }
  return zones;
}

struct Result {
  RefineReport report;
  CheckReport check;
  uint64_t far_triangles = 0, far_below_bound = 0;
  double smallest_input_angle = 360;
};

Result refine_asset(const std::string& backend, const std::string& file, double bound) {
  Pslg p = read_pslg(kDir + file);
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  InitialTriangulation init = triangulate(p, {});
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = bound;
  opt.max_steiner = 1'000'000;  // safety only: a run that needs it has failed
  Result r;
  r.report = refine_on(backend, init.mesh, opt);
  r.check = check_mesh(init.mesh, converged_checks(p, init, opt));
  const std::vector<SmallAngleZone> zones = small_angle_zones(p);
  for (const SmallAngleZone& z : zones) r.smallest_input_angle = std::min(r.smallest_input_angle, z.angle_deg);
  const Mesh& m = init.mesh;
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    bool near = false;
    for (int i = 0; i < 3 && !near; ++i)
      for (const SmallAngleZone& z : zones)
        if (dist2(m.points[m.v(t, i)], z.apex) <= z.reach * z.reach) near = true;
    if (near) continue;
    ++r.far_triangles;
    const TriangleShape sh = shape(m.points[m.v(t, 0)], m.points[m.v(t, 1)], m.points[m.v(t, 2)]);
    if (sh.min_angle_deg() < bound - 1e-9) ++r.far_below_bound;
  }
  return r;
}

class SmallAngles : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { GDMR_SKIP_IF_UNAVAILABLE(GetParam()); }
};

TEST_P(SmallAngles, OneDegreeAndSegmentClustersTerminateWithTheStatedGuarantee) {
  for (const char* file : {"one_degree.poly", "fan_cluster.poly"})
    for (const double bound : {30.0, 33.0}) {
      SCOPED_TRACE(std::string(file) + " -q" + std::to_string(bound));
      const Result r = refine_asset(GetParam(), file, bound);
      EXPECT_NEAR(r.smallest_input_angle, 1.0, 1e-6);
      EXPECT_EQ(r.report.stop, StopReason::kConverged) << r.report.stop_message;
      EXPECT_EQ(r.report.final.poor, 0u);
      EXPECT_TRUE(r.check.ok) << r.check.summary();
      // The exemption is what makes termination possible here, and the refiner and the checker agree on it.
      EXPECT_GT(r.check.exempt_triangles, 0u);
      EXPECT_EQ(r.report.exempt_triangles, r.check.exempt_triangles);
      // Away from the small angles, the bound holds with no exemption at all.
      EXPECT_GT(r.far_triangles, 50u);  // enough of them for the check to mean something (off-centres grade fast)
      EXPECT_EQ(r.far_below_bound, 0u);
      std::printf("[ small ang ] %-16s -q%g: %u iterations, %llu exempt, %llu triangles away from small angles\n",
                  file, bound, r.report.iterations, static_cast<unsigned long long>(r.check.exempt_triangles),
                  static_cast<unsigned long long>(r.far_triangles));
    }
}

INSTANTIATE_TEST_SUITE_P(Backends, SmallAngles, ::testing::ValuesIn(test_backends()), backend_param_name);

}  // namespace
}  // namespace gdmr
