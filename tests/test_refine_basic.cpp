// End-to-end refinement of small in-memory domains on the serial reference backend.
#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry.h"
#include "core/predicates.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

// A structural sanity check independent of check/checker (which has its own tests).
void expect_valid(const Mesh& m) {
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    ASSERT_GT(orient2d(m.points[m.v(t, 0)], m.points[m.v(t, 1)], m.points[m.v(t, 2)]), 0) << "triangle " << t;
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t e = GDMR_EDGE_REF(t, i), tw = m.twin(e);
      if (tw == GDMR_NONE) {
        ASSERT_NE(m.seg(e), GDMR_NONE) << "boundary edge without segment";
        continue;
      }
      ASSERT_EQ(m.twin(tw), e);
      ASSERT_EQ(m.org(tw), m.dst(e));
      ASSERT_EQ(m.dst(tw), m.org(e));
      ASSERT_EQ(m.seg(tw), m.seg(e));
      if (m.seg(e) == GDMR_NONE)
        ASSERT_LE(incircle(m.points[m.org(e)], m.points[m.dst(e)], m.points[m.apex(e)], m.points[m.apex(tw)]), 0);
    }
  }
}

Pslg square_with_hole() {
  Pslg p;
  p.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.4, 0.4}, {0.6, 0.4}, {0.6, 0.6}, {0.4, 0.6}};
  p.point_markers.assign(8, 1);
  p.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}, {4, 5, 2}, {5, 6, 2}, {6, 7, 2}, {7, 4, 2}};
  p.holes = {{{0.5, 0.5}}};
  p.has_segments_section = true;
  return p;
}

double total_area(const Mesh& m) {
  double a = 0;
  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    a += 0.5 * area2(m.points[m.v(t, 0)], m.points[m.v(t, 1)], m.points[m.v(t, 2)]);
  return a;
}

TEST(RefineBasic, SquareWithHoleMeetsAngleBound) {
  InitialTriangulation init = triangulate(square_with_hole(), {});
  EXPECT_NEAR(init.domain_area, 0.96, 1e-12);
  expect_valid(init.mesh);
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = 30;
  opt.max_area = 0.001;
  auto backend = make_cpu_backend();
  Refiner r(*backend, init.mesh, opt);
  const RefineReport& rep = r.run();
  EXPECT_EQ(rep.stop, StopReason::kConverged);
  expect_valid(init.mesh);
  EXPECT_NEAR(total_area(init.mesh), 0.96, 1e-9);
  double min_angle = 180;
  for (uint32_t t = 0; t < init.mesh.num_triangles(); ++t) {
    const TriangleShape s = shape(init.mesh.points[init.mesh.v(t, 0)], init.mesh.points[init.mesh.v(t, 1)],
                                  init.mesh.points[init.mesh.v(t, 2)]);
    min_angle = std::min(min_angle, s.min_angle_deg());
    EXPECT_LE(s.area, 0.001 * (1 + 1e-12));
  }
  EXPECT_GE(min_angle, 30 - 1e-9);
  EXPECT_GT(init.mesh.num_triangles(), 960u);
}

}  // namespace
}  // namespace gdmr
