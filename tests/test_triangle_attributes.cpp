// Vertex attributes interpolated at Steiner points as Triangle does (io/vertex_attributes.h): with attributes
// that are linear functions of x and y, every output vertex — input, on a segment, free, -o2 midpoint — must
// carry the function's value at its own coordinates, to rounding. Checked on real runs of the gdmr program
// (-p, -D, -o2, -r of its own output) and through the API.
#include <cmath>
#include <cstdio>

#include "api/gdmr.h"
#include "triangle_compat_fixture.h"

namespace gdmr {
namespace {

class AttributesTest : public CompatTest {};  // one suite per file (the fixture header is per translation unit)

double f1(double x, double y) { return 1 + 2 * x + 3 * y; }
double f2(double x, double y) { return 0.5 * x - y; }

// An L-shaped domain with a square hole and one free interior input vertex; two attributes per vertex.
std::string attributed_poly() {
  const double v[][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {0.3, 0.3}, {0.6, 0.3}, {0.6, 0.6},
                         {0.3, 0.6}, {1.5, 0.5}};
  std::string s = "11 2 2 0\n";
  char line[160];
  for (int i = 0; i < 11; ++i) {
    std::snprintf(line, sizeof line, "%d %.17g %.17g %.17g %.17g\n", i + 1, v[i][0], v[i][1], f1(v[i][0], v[i][1]),
                  f2(v[i][0], v[i][1]));
    s += line;
  }
  s += "10 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 1\n7 7 8\n8 8 9\n9 9 10\n10 10 7\n1\n1 0.45 0.45\n";
  return s;
}

// Every row of a .node with two attributes holds f1, f2 at its point; returns how many rows were checked.
size_t check_linear(const std::vector<std::vector<std::string>>& node) {
  EXPECT_EQ(node[0][2], "2");
  size_t n = 0;
  for (size_t i = 1; i < node.size(); ++i) {
    const double x = num(node[i][1]), y = num(node[i][2]);
    EXPECT_NEAR(num(node[i][3]), f1(x, y), 1e-12) << "vertex " << node[i][0] << " at " << x << " " << y;
    EXPECT_NEAR(num(node[i][4]), f2(x, y), 1e-12) << "vertex " << node[i][0] << " at " << x << " " << y;
    ++n;
  }
  return n;
}

TEST_F(AttributesTest, LinearAttributesAreReproducedAtEverySteinerPoint) {
  write("l.poly", attributed_poly());
  const CliResult r = gdmr("-pq30a0.002 -Q --output " + q("l.1") + " " + q("l.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto node = records("l.1.node");
  EXPECT_GT(check_linear(node), 800u);
  // Most Steiner points are free (marker 0, off every segment): the barycentric rule is what is tested.
  size_t free_points = 0;
  for (size_t i = 12; i < node.size(); ++i) free_points += node[i][5] == "0";
  EXPECT_GT(free_points, 500u);
}

TEST_F(AttributesTest, LinearAttributesWithConformingDelaunayAndSecondOrder) {
  write("l.poly", attributed_poly());
  CliResult r = gdmr("-pDq25a0.01 -Q --output " + q("d.1") + " " + q("l.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(check_linear(records("d.1.node")), 100u);
  // -o2: the midpoint nodes get the mean of their edge's ends, which is f at the midpoint.
  r = gdmr("-pq30a0.02o2 -Q --output " + q("o.1") + " " + q("l.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto node = records("o.1.node"), ele = records("o.1.ele");
  check_linear(node);
  ASSERT_EQ(ele[0][1], "6");
  EXPECT_GT(node.size() - 1, 2 * (ele.size() - 1) / 2);  // midpoints: about 1.5 per triangle
}

TEST_F(AttributesTest, LinearAttributesSurviveRefiningTheOutputAgain) {
  write("l.poly", attributed_poly());
  ASSERT_EQ(gdmr("-pq25a0.02 -Q --output " + q("l.1") + " " + q("l.poly")).status, 0);
  const CliResult r = gdmr("-rpq33a0.002 -Q " + q("l.1"));  // reads l.1.node/.ele/.poly, writes l.2.*
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(check_linear(records("l.2.node")), 1000u);
}

TEST_F(AttributesTest, ApiArraysCarryInterpolatedAttributes) {
  write("l.poly", attributed_poly());
  MeshOptions opt;
  opt.min_angle_deg = 30;
  opt.max_area = 0.002;
  opt.backend = "cpu";
  Mesher m(read_input(path("l.poly")), opt);
  m.run();
  const MeshArrays a = m.arrays();
  ASSERT_EQ(a.num_vertex_attributes, 2);
  ASSERT_EQ(a.vertex_attributes.size(), 2 * a.num_vertices());
  EXPECT_GT(a.num_vertices(), 800u);
  for (size_t v = 0; v < a.num_vertices(); ++v) {
    const double x = a.vertices[2 * v], y = a.vertices[2 * v + 1];
    ASSERT_NEAR(a.vertex_attributes[2 * v], f1(x, y), 1e-12) << v;
    ASSERT_NEAR(a.vertex_attributes[2 * v + 1], f2(x, y), 1e-12) << v;
  }
}

}  // namespace
}  // namespace gdmr
