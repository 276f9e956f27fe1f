// Messy input that Triangle meshes, meshed the same way by default: segments that cross are split at the
// crossing (io/pslg_validate.h, io/segment_crossings.h), segments outside the domain are dropped
// (triangulate/initial_triangulation.h), each with a warning naming the segments and their lines; the meshes are
// valid by the independent checker. --strict-segments keeps the refusals (tests/test_bad_input.cpp).
#include <random>

#include "check/checker.h"
#include "core/predicates.h"
#include "io/pslg_validate.h"
#include "triangle_compat_fixture.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

class MessyInputTest : public CompatTest {};  // one suite per file (the fixture header is per translation unit)

// A square with two slits crossing inside it, and a dangling segment outside it (vertices 9, 10).
constexpr const char* kMessy = R"(10 2 1 0
1 0 0 0
2 1 0 0
3 1 1 2
4 0 1 0
5 0.2 0.3 0
6 0.8 0.7 1
7 0.3 0.8 1
8 0.7 0.1 0
9 2 2 0
10 3 2 0
7 0
1 1 2
2 2 3
3 3 4
4 4 1
5 5 6
6 7 8
7 9 10
0
)";

// Validates (default: crossings split), triangulates (default: strays dropped) and checks the initial mesh.
CheckReport mesh_and_check(Pslg& p, std::vector<std::string>& warnings, InitialTriangulation& init) {
  validate_pslg(p, warnings);
  init = triangulate(p, {});
  drop_segments(p, init.dropped_segments);
  CheckOptions c;
  c.pslg = &p;
  c.expected_area = init.domain_area;
  return check_mesh(init.mesh, c);
}

TEST_F(MessyInputTest, CrossingSegmentsAreSplitAndStraySegmentsDroppedWithWarnings) {
  write("m.poly", kMessy);
  const CliResult r = gdmr("-pq30a0.01 --check --output " + q("m.1") + " " + q("m.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("check        ok"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("m.poly:17: segment 5 crosses segment 6 (" + path("m.poly") + ":18) at ("), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("m.poly:19: segment 7 lies outside the domain (in a hole or the exterior): dropped"),
            std::string::npos)
      << r.err;
  // The crossing point is vertex 11, after the input's; its attribute interpolated along segment 5 (0 to 1).
  const auto node = records("m.1.node");
  const double x = num(node[11][1]), y = num(node[11][2]);
  EXPECT_NEAR(x, 0.2 + 0.6 * (y - 0.3) / 0.4, 1e-12);  // on segment 5's line
  EXPECT_NEAR(num(node[11][3]), (x - 0.2) / 0.6, 1e-12);
  // The dropped segment's vertices are written (as Triangle does, unused) and no subsegment uses them.
  const auto poly = records("m.1.poly");
  for (size_t i = 2; i < 2 + std::stoul(poly[1][0]); ++i) {
    EXPECT_NE(poly[i][1], "9");
    EXPECT_NE(poly[i][1], "10");
  }
}

TEST_F(MessyInputTest, StrictSegmentsKeepsTheRefusals) {
  write("m.poly", kMessy);
  CliResult r = gdmr("-pq30 --strict-segments --output " + q("m.1") + " " + q("m.poly"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("m.poly:17: segment 5 crosses segment 6"), std::string::npos) << r.err;
  std::string no_cross = kMessy;
  no_cross.replace(no_cross.find("6 7 8"), 5, "6 5 7");
  write("s.poly", no_cross);
  r = gdmr("-pq30 --strict-segments --output " + q("s.1") + " " + q("s.poly"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("segment 7 lies outside the domain (in a hole or the exterior): it cannot be meshed"),
            std::string::npos)
      << r.err;
}

TEST(MessyInput, ThreeSegmentsThroughOnePointAndASegmentInAHole) {
  Pslg p;
  p.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.2, 0.5}, {0.8, 0.5}, {0.5, 0.2}, {0.5, 0.8}, {0.3, 0.3}, {0.7, 0.7},
              // a hole (0.05 .. 0.15)^2 with a segment inside it
              {0.05, 0.05}, {0.15, 0.05}, {0.15, 0.15}, {0.05, 0.15}, {0.08, 0.1}, {0.12, 0.1}};
  p.point_markers.assign(p.points.size(), 0);
  p.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}, {4, 5, 2}, {6, 7, 3}, {8, 9, 4},
                {10, 11, 0}, {11, 12, 0}, {12, 13, 0}, {13, 10, 0}, {14, 15, 5}};
  p.holes = {{{0.1, 0.12}}};
  p.has_segments_section = true;
  std::vector<std::string> warnings;
  InitialTriangulation init;
  const CheckReport c = mesh_and_check(p, warnings, init);
  EXPECT_TRUE(c.ok) << (c.errors.empty() ? "" : c.errors[0]);
  EXPECT_EQ(init.dropped_segments.size(), 1u);  // the one in the hole
  EXPECT_NEAR(init.domain_area, 1 - 0.01, 1e-12);
  size_t crossings = 0;
  for (const std::string& w : warnings) crossings += w.find(" crosses ") != std::string::npos;
  EXPECT_EQ(crossings, 3u) << "three pairs cross";
  // The three slits are split into pieces that meet at the crossing point(s) and cross nothing any more.
  EXPECT_GE(p.segments.size(), 4u + 6u + 4u);  // outer, slits in pieces, hole (the dropped one gone)
  for (size_t s = 0; s < p.segments.size(); ++s)
    for (size_t t = s + 1; t < p.segments.size(); ++t) {
      const Vec2 a = p.points[p.segments[s].a], b = p.points[p.segments[s].b];
      const Vec2 e = p.points[p.segments[t].a], f = p.points[p.segments[t].b];
      EXPECT_FALSE(orient2d(a, b, e) * orient2d(a, b, f) < 0 && orient2d(e, f, a) * orient2d(e, f, b) < 0)
          << s << " " << t;
    }
}

TEST(MessyInput, RandomCrossingSlitsInABoxGiveValidMeshes) {
  // The broad-phase test's random segments (tests/test_bad_input.cpp), inside a box: dozens of crossings each.
  for (int seed = 0; seed < 12; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(0, 100), uy(0, 10), len(-1.5, 1.5);
    Pslg p;
    p.points = {{-5, -5}, {105, -5}, {105, 15}, {-5, 15}};
    p.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
    for (int i = 0; i < 40 + 10 * seed; ++i) {
      const Vec2 a{ux(rng), uy(rng)};
      const double scale = i % 17 == 0 ? 20 : 1;
      const uint32_t k = static_cast<uint32_t>(p.points.size());
      p.points.push_back(a);
      p.points.push_back({std::clamp(a.x + scale * len(rng), -4.0, 104.0), std::clamp(a.y + scale * len(rng), -4.0, 14.0)});
      p.segments.push_back({k, k + 1, 2});
    }
    p.point_markers.assign(p.points.size(), 0);
    p.has_segments_section = true;
    std::vector<std::string> warnings;
    InitialTriangulation init;
    const CheckReport c = mesh_and_check(p, warnings, init);
    EXPECT_TRUE(c.ok) << "seed " << seed << ": " << (c.errors.empty() ? "" : c.errors[0]);
    EXPECT_NEAR(init.domain_area, 110.0 * 20.0, 1e-9) << "seed " << seed;
  }
}

}  // namespace
}  // namespace gdmr
