// Triangle's boundary-marker rules (io/boundary_markers.h) on a real run of the gdmr program: a unit square whose
// bottom segment is marked 5 and other sides 0, corner (1, 1) with its own input marker 3, a square hole whose
// segments are marked 0, a slit marked 7 and an interior segment marked 0. Every output vertex and edge is
// classified by where it lies, independently of the writer, and compared with what Triangle's documentation
// states; -B leaves the markers out; the API's arrays carry the same markers as the files.
#include <cmath>
#include <map>

#include "api/gdmr.h"
#include "triangle_compat_fixture.h"

namespace gdmr {
namespace {

class MarkersTest : public CompatTest {};  // one suite per file (the fixture header is per translation unit)

constexpr const char* kMarkedPoly = R"(12 2 0 1
1 0 0 0
2 1 0 0
3 1 1 3
4 0 1 0
5 0.4 0.3 0
6 0.6 0.3 0
7 0.6 0.5 0
8 0.4 0.5 0
9 0.2 0.85 0
10 0.8 0.85 0
11 0.15 0.1 0
12 0.15 0.25 0
10 1
1 1 2 5
2 2 3 0
3 3 4 0
4 4 1 0
5 5 6 0
6 6 7 0
7 7 8 0
8 8 5 0
9 9 10 7
10 11 12 0
1
1 0.5 0.4
)";

struct P {
  double x, y;
};

bool between(double v, double lo, double hi) { return v >= lo && v <= hi; }
// Which piece of the input a point lies on: 'b' bottom (marker 5), 'o' other outer side, 'h' hole side,
// 's' slit, 'i' interior segment, '-' none. The corner (1, 1) is 'c'.
char where(P p) {
  if (p.x == 1 && p.y == 1) return 'c';
  if (p.y == 0) return 'b';
  if (p.x == 0 || p.x == 1 || p.y == 1) return 'o';
  const bool hx = between(p.x, 0.4, 0.6), hy = between(p.y, 0.3, 0.5);
  if ((hx && (p.y == 0.3 || p.y == 0.5)) || (hy && (p.x == 0.4 || p.x == 0.6))) return 'h';
  if (p.y == 0.85 && between(p.x, 0.2, 0.8)) return 's';
  if (p.x == 0.15 && between(p.y, 0.1, 0.25)) return 'i';
  return '-';
}

int expected_vertex_marker(P p) {
  switch (where(p)) {
    case 'c': return 3;  // its own nonzero input marker wins over the segments around it
    case 'b': return 5;  // on a segment marked 5, its end points (0,0) and (1,0) included
    case 'o':
    case 'h': return 1;  // on the boundary (hole boundaries too), segments marked 0
    case 's': return 7;  // on the slit, Steiner points and input ends alike
    default: return 0;   // inside, the ends of the interior segment marked 0 included
  }
}

// The edge between a and b lies on a straight input piece when both ends do (a chord between two sides is an
// interior edge).
int expected_edge_marker(P a, P b) {
  auto both = [&](auto on) { return on(a) && on(b); };
  if (both([](P p) { return p.y == 0; })) return 5;
  if (both([](P p) { return p.x == 0; }) || both([](P p) { return p.x == 1; }) || both([](P p) { return p.y == 1; }))
    return 1;
  for (double y : {0.3, 0.5})
    if (both([y](P p) { return p.y == y && between(p.x, 0.4, 0.6); })) return 1;
  for (double x : {0.4, 0.6})
    if (both([x](P p) { return p.x == x && between(p.y, 0.3, 0.5); })) return 1;
  if (both([](P p) { return p.y == 0.85 && between(p.x, 0.2, 0.8); })) return 7;
  return 0;  // interior, the interior segment marked 0 included
}

TEST_F(MarkersTest, MarkersFollowTrianglesRulesForVerticesAndEdges) {
  write("m.poly", kMarkedPoly);
  const CliResult r = gdmr("-pq30a0.01e -Q --output " + q("m.1") + " " + q("m.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto node = records("m.1.node");
  ASSERT_EQ(node[0].size(), 4u);
  EXPECT_EQ(node[0][3], "1");
  std::vector<P> pts;
  std::map<int, int> seen;
  for (size_t i = 1; i < node.size(); ++i) {
    const P p{num(node[i][1]), num(node[i][2])};
    pts.push_back(p);
    EXPECT_EQ(std::stoi(node[i][3]), expected_vertex_marker(p)) << "vertex " << node[i][0] << " at " << p.x << " "
                                                                 << p.y;
    ++seen[std::stoi(node[i][3])];
  }
  // Each rule was exercised by more than the input vertices: refinement split every kind of segment.
  EXPECT_EQ(seen[3], 1);
  EXPECT_GT(seen[5], 4);
  EXPECT_GT(seen[7], 4);
  EXPECT_GT(seen[1], 20);
  EXPECT_GT(seen[0], 20);

  const auto edge = records("m.1.edge");
  ASSERT_EQ(edge[0][1], "1");
  std::map<int, int> edge_seen;
  for (size_t i = 1; i < edge.size(); ++i) {
    const P a = pts[std::stoul(edge[i][1]) - 1], b = pts[std::stoul(edge[i][2]) - 1];
    EXPECT_EQ(std::stoi(edge[i][3]), expected_edge_marker(a, b))
        << "edge " << edge[i][0] << ": " << a.x << " " << a.y << " - " << b.x << " " << b.y;
    ++edge_seen[std::stoi(edge[i][3])];
  }
  EXPECT_GT(edge_seen[1], 20);
  EXPECT_GT(edge_seen[5], 4);
  EXPECT_GE(edge_seen[7], 3);  // the slit was split (both sides are the same edges: each listed once)
  // The output .poly lists subsegments with the same markers: no subsegment of the boundary carries 0.
  const auto poly = records("m.1.poly");
  const size_t nsub = std::stoul(poly[1][0]);
  for (size_t i = 2; i < 2 + nsub; ++i) {
    const P a = pts[std::stoul(poly[i][1]) - 1], b = pts[std::stoul(poly[i][2]) - 1];
    EXPECT_EQ(std::stoi(poly[i][3]), expected_edge_marker(a, b)) << "subsegment " << poly[i][0];
  }
}

TEST_F(MarkersTest, DashBLeavesBoundaryMarkersOut) {
  write("m.poly", kMarkedPoly);
  const CliResult r = gdmr("-pq30Be -Q --output " + q("m.1") + " " + q("m.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto node = records("m.1.node"), edge = records("m.1.edge"), poly = records("m.1.poly");
  EXPECT_EQ(node[0][3], "0");
  for (size_t i = 1; i < node.size(); ++i) ASSERT_EQ(node[i].size(), 3u) << "vertex " << i;
  EXPECT_EQ(edge[0][1], "0");
  for (size_t i = 1; i < edge.size(); ++i) ASSERT_EQ(edge[i].size(), 3u);
  EXPECT_EQ(poly[0][3], "0");
  EXPECT_EQ(poly[1][1], "0");
  const size_t nsub = std::stoul(poly[1][0]);
  for (size_t i = 2; i < 2 + nsub; ++i) ASSERT_EQ(poly[i].size(), 3u);
}

TEST_F(MarkersTest, ApiArraysCarryTheSameMarkers) {
  write("m.poly", kMarkedPoly);
  MeshOptions opt;
  opt.min_angle_deg = 30;
  opt.max_area = 0.01;
  opt.backend = "cpu";
  Mesher m(read_input(path("m.poly")), opt);
  m.run();
  const MeshArrays a = m.arrays();
  for (size_t v = 0; v < a.num_vertices(); ++v) {
    const P p{a.vertices[2 * v], a.vertices[2 * v + 1]};
    ASSERT_EQ(a.vertex_markers[v], expected_vertex_marker(p)) << p.x << " " << p.y;
  }
  for (size_t s = 0; s < a.num_segments(); ++s) {
    const uint32_t i = a.segments[2 * s], j = a.segments[2 * s + 1];
    const P pa{a.vertices[2 * i], a.vertices[2 * i + 1]}, pb{a.vertices[2 * j], a.vertices[2 * j + 1]};
    ASSERT_EQ(a.segment_markers[s], expected_edge_marker(pa, pb));
  }
}

}  // namespace
}  // namespace gdmr
