// Output formats: Triangle files, VTU, SVG, PNG and the stats JSON, written from hand-built meshes and read back.
#include <gtest/gtest.h>

#include "file_records.h"
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/adjacency.h"
#include "core/error.h"
#include "core/geometry.h"
#include "io/mesh_reader.h"
#include "io/stats_json.h"
#include "io/svg_writer.h"
#include "io/triangle_writer.h"
#include "io/vtu_writer.h"

namespace gdmr {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class WritersTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("gdmr_writers_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::string slurp(const std::string& p) { return testing_files::slurp(p); }
std::vector<std::vector<std::string>> records(const std::string& p) { return testing_files::records(p); }

size_t count(const std::string& hay, const std::string& needle) {
  size_t n = 0;
  for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + needle.size())) ++n;
  return n;
}

// The unit square as two triangles, with segments on all four sides:
//   3 ---- 2      t0 = (0, 1, 2), t1 = (0, 2, 3); t0's edge 2 (2 -> 0) is t1's edge 0 (0 -> 2).
//   |  t1 /|
//   |   /  |      Triangle's neighbour j is opposite vertex j:
//   | / t0 |        t0: opposite 0 -> none, opposite 1 (edge 2-0) -> t1, opposite 2 -> none
//   0 ---- 1        t1: opposite 0 -> none, opposite 2 -> none... opposite 3 (edge 0-2) -> t0
struct Square {
  Mesh m;
  Pslg in;
  Square() {
    in.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    in.point_markers = {5, 6, 7, 8};
    in.num_point_attrs = 1;
    in.point_attrs = {{10}, {20}, {30}, {40}};
    in.segments = {{0, 1, 11}, {1, 2, 12}, {2, 3, 13}, {3, 0, 14}};
    in.holes = {{{5, 5}}};
    in.regions = {Region{{0.7, 0.2}, 3.5, 0.25}};
    in.has_segments_section = true;
    m.points = in.points;
    m.vert_kind.assign(4, GDMR_VERT_INPUT);
    m.num_input_vertices = 4;
    m.segments = in.segments;
    m.regions = in.regions;
    m.add_triangle(0, 1, 2, 0);
    m.add_triangle(0, 2, 3, GDMR_NONE);
    // Linked by hand so the .neigh convention is checked against a known answer, not against link_neighbours.
    m.tri_n[3 * 0 + 2] = GDMR_EDGE_REF(1u, 0u);
    m.tri_n[3 * 1 + 0] = GDMR_EDGE_REF(0u, 2u);
    m.tri_seg = {0, 1, GDMR_NONE, GDMR_NONE, 2, 3};
  }
};

// An n x n grid of cells over an awkwardly placed rectangle (coordinates with no short decimal form), each cell
// cut into two triangles. The four corners are input vertices; the other boundary vertices are Steiner points on
// the side's segment; interior vertices are free. `skip_quadrant` leaves out the cells of the upper right
// quarter (an L-shaped domain; its boundary there has no segments). One unused vertex is appended at the end.
struct Grid {
  Mesh m;
  Pslg in;
  int n;
  double x0 = -3.14159265358979, y0 = 2.718281828459045, h = 0.1 / 3;
  uint32_t id(int i, int j) const { return ids.at({i, j}); }
  std::map<std::pair<int, int>, uint32_t> ids;

  explicit Grid(int n_, bool skip_quadrant = false) : n(n_) {
    auto P = [&](int i, int j) { return Vec2{x0 + i * h, y0 + j * h}; };
    in.points = {P(0, 0), P(n, 0), P(n, n), P(0, n)};
    in.point_markers = {1, 2, 3, 4};
    in.num_point_attrs = 1;
    in.point_attrs = {{0}, {8}, {16}, {24}};
    in.segments = {{0, 1, 21}, {1, 2, 22}, {2, 3, 23}, {3, 0, 24}};
    in.has_segments_section = true;
    m.points = in.points;
    m.vert_kind.assign(4, GDMR_VERT_INPUT);
    m.num_input_vertices = 4;
    m.segments = in.segments;
    ids[{0, 0}] = 0, ids[{n, 0}] = 1, ids[{n, n}] = 2, ids[{0, n}] = 3;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        if (ids.count({i, j})) continue;
        uint32_t kind = GDMR_VERT_FREE;
        if (j == 0) kind = 0;
        else if (i == n) kind = 1;
        else if (j == n) kind = 2;
        else if (i == 0) kind = 3;
        ids[{i, j}] = m.num_vertices();
        m.points.push_back(P(i, j));
        m.vert_kind.push_back(kind);
      }
    auto skipped = [&](int i, int j) { return skip_quadrant && 2 * i >= n && 2 * j >= n; };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (skipped(i, j)) continue;
        m.add_triangle(id(i, j), id(i + 1, j), id(i + 1, j + 1), GDMR_NONE);
        m.add_triangle(id(i, j), id(i + 1, j + 1), id(i, j + 1), GDMR_NONE);
      }
    link_neighbours(m);
    // Boundary edges on the outer rectangle carry their side's segment.
    for (uint32_t t = 0; t < m.num_triangles(); ++t)
      for (uint32_t e = 0; e < 3; ++e) {
        const uint32_t a = m.tri_v[3 * t + e], b = m.tri_v[3 * t + (e + 1) % 3];
        const Vec2 pa = m.points[a], pb = m.points[b];
        if (m.tri_n[3 * t + e] != GDMR_NONE) continue;
        if (pa.y == y0 && pb.y == y0) m.tri_seg[3 * t + e] = 0;
        else if (pa.x == P(n, 0).x && pb.x == P(n, 0).x) m.tri_seg[3 * t + e] = 1;
        else if (pa.y == P(0, n).y && pb.y == P(0, n).y) m.tri_seg[3 * t + e] = 2;
        else if (pa.x == x0 && pb.x == x0) m.tri_seg[3 * t + e] = 3;
      }
    m.points.push_back({100, 100});  // unused (think: a point inside a hole)
    m.vert_kind.push_back(GDMR_VERT_FREE);
  }
};

// ---- Triangle files -----------------------------------------------------------------------------------------

TEST_F(WritersTest, SquareTriangleFilesOneBased) {
  Square s;
  TriangleOutputOptions o;
  o.write_edges = o.write_neigh = o.region_attributes = true;
  const auto files = write_triangle_files(path("sq.1"), s.m, s.in, o);
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(files[0], path("sq.1.node"));
  EXPECT_EQ(files[4], path("sq.1.neigh"));

  const auto node = records(path("sq.1.node"));
  ASSERT_EQ(node.size(), 5u);
  EXPECT_EQ(node[0], (std::vector<std::string>{"4", "2", "1", "1"}));
  EXPECT_EQ(node[1], (std::vector<std::string>{"1", "0", "0", "10", "5"}));
  EXPECT_EQ(node[3], (std::vector<std::string>{"3", "1", "1", "30", "7"}));

  const auto ele = records(path("sq.1.ele"));
  ASSERT_EQ(ele.size(), 3u);
  EXPECT_EQ(ele[0], (std::vector<std::string>{"2", "3", "1"}));
  EXPECT_EQ(ele[1], (std::vector<std::string>{"1", "1", "2", "3", "3.5"}));
  EXPECT_EQ(ele[2], (std::vector<std::string>{"2", "1", "3", "4", "0"}));  // outside every region

  const auto neigh = records(path("sq.1.neigh"));
  ASSERT_EQ(neigh.size(), 3u);
  EXPECT_EQ(neigh[0], (std::vector<std::string>{"2", "3"}));
  EXPECT_EQ(neigh[1], (std::vector<std::string>{"1", "-1", "2", "-1"}));
  EXPECT_EQ(neigh[2], (std::vector<std::string>{"2", "-1", "-1", "1"}));

  // .poly: no vertices, 4 subsegments with their markers, the hole, the region.
  const auto poly = records(path("sq.1.poly"));
  ASSERT_EQ(poly.size(), 1u + 1 + 4 + 1 + 1 + 1 + 1);
  EXPECT_EQ(poly[0], (std::vector<std::string>{"0", "2", "1", "1"}));
  EXPECT_EQ(poly[1], (std::vector<std::string>{"4", "1"}));
  std::map<std::pair<std::string, std::string>, std::string> seg_marker;
  for (int i = 2; i < 6; ++i) seg_marker[{poly[i][1], poly[i][2]}] = poly[i][3];
  EXPECT_EQ(seg_marker[std::make_pair(std::string("1"), std::string("2"))], "11");
  EXPECT_EQ(seg_marker[std::make_pair(std::string("2"), std::string("3"))], "12");
  EXPECT_EQ(seg_marker[std::make_pair(std::string("3"), std::string("4"))], "13");
  EXPECT_EQ(seg_marker[std::make_pair(std::string("4"), std::string("1"))], "14");
  EXPECT_EQ(poly[6], (std::vector<std::string>{"1"}));
  EXPECT_EQ(poly[7], (std::vector<std::string>{"1", "5", "5"}));
  EXPECT_EQ(poly[8], (std::vector<std::string>{"1"}));
  EXPECT_EQ(poly[9], (std::vector<std::string>{"1", "0.7", "0.2", "3.5", "0.25"}));

  // .edge: 5 edges, the diagonal (interior) with marker 0.
  const auto edge = records(path("sq.1.edge"));
  ASSERT_EQ(edge.size(), 6u);
  EXPECT_EQ(edge[0], (std::vector<std::string>{"5", "1"}));
  int interior = 0;
  for (size_t i = 1; i < edge.size(); ++i) {
    const bool diagonal = (edge[i][1] == "3" && edge[i][2] == "1") || (edge[i][1] == "1" && edge[i][2] == "3");
    if (diagonal) {
      EXPECT_EQ(edge[i][3], "0");
      ++interior;
    } else {
      EXPECT_NE(edge[i][3], "0");
    }
  }
  EXPECT_EQ(interior, 1);
}

TEST_F(WritersTest, ZeroBasedNumberingAndSwitches) {
  Square s;
  TriangleOutputOptions o;
  o.zero_based = true;
  o.write_poly = false;
  o.write_neigh = true;
  const auto files = write_triangle_files(path("z"), s.m, s.in, o);
  EXPECT_EQ(files, (std::vector<std::string>{path("z.node"), path("z.ele"), path("z.neigh")}));
  EXPECT_FALSE(fs::exists(path("z.poly")));
  EXPECT_EQ(records(path("z.node"))[1][0], "0");
  EXPECT_EQ(records(path("z.ele"))[1], (std::vector<std::string>{"0", "0", "1", "2"}));
  EXPECT_EQ(records(path("z.ele"))[0], (std::vector<std::string>{"2", "3", "0"}));
  const auto neigh = records(path("z.neigh"));
  EXPECT_EQ(neigh[1], (std::vector<std::string>{"0", "-1", "1", "-1"}));
  EXPECT_EQ(neigh[2], (std::vector<std::string>{"1", "-1", "-1", "0"}));

  // An input numbered from 0 keeps that numbering without -z.
  s.in.first_index = 0;
  TriangleOutputOptions plain;
  plain.write_poly = false;
  write_triangle_files(path("f0"), s.m, s.in, plain);
  EXPECT_EQ(records(path("f0.ele"))[1], (std::vector<std::string>{"0", "0", "1", "2"}));
}

TEST_F(WritersTest, GridRoundTripIsBitExactWithMarkersAndAttributes) {
  Grid g(6);
  TriangleOutputOptions o;
  o.write_neigh = o.write_edges = true;
  write_triangle_files(path("g"), g.m, g.in, o);

  TriangleMeshFileInfo info;
  const Mesh r = read_triangle_mesh(path("g.node"), path("g.ele"), &info);
  ASSERT_EQ(r.num_vertices(), g.m.num_vertices());  // the unused vertex too
  ASSERT_EQ(r.num_triangles(), g.m.num_triangles());
  for (uint32_t v = 0; v < r.num_vertices(); ++v) {
    EXPECT_EQ(std::memcmp(&r.points[v], &g.m.points[v], sizeof(Vec2)), 0) << "vertex " << v;
    EXPECT_EQ(r.vert_kind[v], GDMR_VERT_FREE);
  }
  EXPECT_EQ(r.tri_v, g.m.tri_v);
  EXPECT_EQ(r.tri_n, g.m.tri_n);
  EXPECT_EQ(r.num_input_vertices, r.num_vertices());
  EXPECT_EQ(info.first_index, 1);

  // Markers: corners keep theirs, Steiner points on a side take the side's marker, free ones 0.
  ASSERT_EQ(info.point_markers.size(), g.m.num_vertices());
  EXPECT_EQ(info.point_markers[g.id(0, 0)], 1);
  EXPECT_EQ(info.point_markers[g.id(6, 6)], 3);
  EXPECT_EQ(info.point_markers[g.id(3, 0)], 21);
  EXPECT_EQ(info.point_markers[g.id(6, 2)], 22);
  EXPECT_EQ(info.point_markers[g.id(1, 6)], 23);
  EXPECT_EQ(info.point_markers[g.id(0, 5)], 24);
  EXPECT_EQ(info.point_markers[g.id(2, 3)], 0);
  EXPECT_EQ(info.point_markers.back(), 0);
  // Attributes: interpolated along the segment (0 -> 8 on the bottom side), 0 inside.
  ASSERT_EQ(info.num_point_attrs, 1);
  EXPECT_NEAR(info.point_attrs[g.id(3, 0)][0], 4.0, 1e-12);
  EXPECT_NEAR(info.point_attrs[g.id(6, 3)][0], 12.0, 1e-12);
  EXPECT_EQ(info.point_attrs[g.id(2, 3)][0], 0.0);
  EXPECT_EQ(info.point_attrs[g.id(6, 6)][0], 16.0);

  // .neigh against the mesh's own links, through Triangle's convention.
  const auto neigh = records(path("g.neigh"));
  ASSERT_EQ(neigh.size(), g.m.num_triangles() + 1u);
  for (uint32_t t = 0; t < g.m.num_triangles(); ++t)
    for (int j = 0; j < 3; ++j) {
      const uint32_t tw = g.m.tri_n[3 * t + (j + 1) % 3];
      const long expect = tw == GDMR_NONE ? -1 : long(GDMR_EDGE_TRI(tw)) + 1;
      EXPECT_EQ(std::stol(neigh[t + 1][1 + j]), expect) << "triangle " << t << " neighbour " << j;
    }
  // Euler: E = V + T - 1 for a disc (the unused vertex does not count).
  const auto edge = records(path("g.edge"));
  const long ev = 7 * 7, et = 2 * 36;
  EXPECT_EQ(std::stol(edge[0][0]), ev + et - 1);
  EXPECT_EQ(edge.size(), size_t(ev + et));
  EXPECT_EQ(std::stol(records(path("g.poly"))[1][0]), 4 * 6);  // 6 subsegments per side
}

TEST_F(WritersTest, ReaderHandlesCommentsZeroBasedMirroredAndAttributes) {
  std::ofstream(path("a.node")) << "# a comment\n\n4 2 0 0\n0 0 0\n1 1 0  # trailing comment\n2 1 1\n3 0 1\n";
  // Both triangles listed clockwise (a mirrored export); attributes 7 and 2 become regions.
  std::ofstream(path("a.ele")) << "2 3 1\n0 0 2 1 7\n1 0 3 2 2\n";
  TriangleMeshFileInfo info;
  const Mesh m = read_triangle_mesh(path("a.node"), path("a.ele"), &info);
  EXPECT_EQ(info.first_index, 0);
  ASSERT_EQ(m.num_triangles(), 2u);
  for (uint32_t t = 0; t < 2; ++t)
    EXPECT_GT(area2(m.points[m.v(t, 0)], m.points[m.v(t, 1)], m.points[m.v(t, 2)]), 0) << t;
  ASSERT_EQ(m.regions.size(), 2u);
  EXPECT_EQ(m.regions[m.tri_region[0]].attribute, 7);
  EXPECT_EQ(m.regions[m.tri_region[1]].attribute, 2);
  EXPECT_EQ(info.triangle_attrs, (std::vector<double>{7, 2}));
  int linked = 0;
  for (uint32_t n : m.tri_n) linked += n != GDMR_NONE;
  EXPECT_EQ(linked, 2);

  // Region attributes survive a write with -A.
  TriangleOutputOptions o;
  o.region_attributes = true;
  o.write_poly = false;
  Pslg none;
  none.first_index = info.first_index;
  write_triangle_files(path("b"), m, none, o);
  EXPECT_EQ(records(path("b.ele"))[1].back(), "7");
  EXPECT_EQ(records(path("b.ele"))[2].back(), "2");
}

TEST_F(WritersTest, ReaderErrorsNameFileAndLine) {
  std::ofstream(path("e.node")) << "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n";
  std::ofstream(path("bad_vertex.ele")) << "1 3 0\n# hi\n1 1 2 9\n";
  std::ofstream(path("bad_number.node")) << "2 2 0 0\n1 0 0\n2 1.0x 0\n";
  std::ofstream(path("short.ele")) << "2 3 0\n1 1 2 3\n";
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(message([&] { read_triangle_mesh(path("e.node"), path("bad_vertex.ele")); })
                .rfind(path("bad_vertex.ele") + ":3: ", 0),
            0u);
  EXPECT_EQ(message([&] { read_triangle_mesh(path("bad_number.node"), path("short.ele")); })
                .rfind(path("bad_number.node") + ":3: ", 0),
            0u);
  EXPECT_NE(message([&] { read_triangle_mesh(path("e.node"), path("short.ele")); }).find("end of file"),
            std::string::npos);
  EXPECT_NE(message([&] { read_triangle_mesh(path("missing.node"), path("short.ele")); }).find("missing.node"),
            std::string::npos);
}

// ---- VTU ----------------------------------------------------------------------------------------------------

// The text between <DataArray ... Name="name" ...> and </DataArray>, split into tokens.
std::vector<std::string> vtu_array(const std::string& xml, const std::string& name) {
  const size_t at = xml.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const size_t b = xml.find('>', at) + 1, e = xml.find("</DataArray>", b);
  std::istringstream in(xml.substr(b, e - b));
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

TEST_F(WritersTest, VtuHasCellsPointsAndFields) {
  Grid g(3);
  write_vtu(path("g.vtu"), g.m, &g.in);
  const std::string x = slurp(path("g.vtu"));
  EXPECT_EQ(x.rfind("<?xml", 0), 0u);
  EXPECT_NE(x.find("NumberOfCells=\"18\""), std::string::npos);
  EXPECT_NE(x.find("NumberOfPoints=\"" + std::to_string(g.m.num_vertices()) + "\""), std::string::npos);
  EXPECT_EQ(vtu_array(x, "connectivity").size(), 3u * 18);
  EXPECT_EQ(vtu_array(x, "offsets").back(), "54");
  const auto types = vtu_array(x, "types");
  ASSERT_EQ(types.size(), 18u);
  for (const auto& t : types) EXPECT_EQ(t, "5");
  const auto pts = vtu_array(x, "Points");
  ASSERT_EQ(pts.size(), 3u * g.m.num_vertices());
  EXPECT_EQ(std::stod(pts[3 * 5]), g.m.points[5].x);  // bit-exact through the text
  EXPECT_EQ(pts[3 * 5 + 2], "0");
  const auto q = vtu_array(x, "quality"), a = vtu_array(x, "min_angle"), r = vtu_array(x, "region");
  ASSERT_EQ(q.size(), 18u);
  ASSERT_EQ(a.size(), 18u);
  ASSERT_EQ(r.size(), 18u);
  EXPECT_NEAR(std::stod(a[0]), 45.0, 1e-9);
  EXPECT_NEAR(std::stod(q[0]), shape({0, 0}, {1, 0}, {1, 1}).quality(), 1e-12);
  EXPECT_EQ(r[0], "-1");
  const auto marker = vtu_array(x, "marker"), kind = vtu_array(x, "kind");
  ASSERT_EQ(kind.size(), g.m.num_vertices());
  EXPECT_EQ(kind[0], "0");
  EXPECT_EQ(kind[g.id(1, 0)], "1");
  EXPECT_EQ(kind[g.id(1, 1)], "2");
  EXPECT_EQ(marker[0], "1");
  EXPECT_EQ(marker[g.id(1, 0)], "21");
  EXPECT_EQ(marker[g.id(1, 1)], "0");
}

// ---- SVG ----------------------------------------------------------------------------------------------------

TEST_F(WritersTest, SvgHasOnePolygonPerTriangle) {
  Grid g(5, /*skip_quadrant=*/true);
  SvgOptions o;
  o.width_px = 400;
  write_svg(path("g.svg"), g.m, o);
  const std::string s = slurp(path("g.svg"));
  EXPECT_EQ(s.rfind("<svg", 0), 0u);
  EXPECT_EQ(s.substr(s.size() - 7), "</svg>\n");
  EXPECT_EQ(count(s, "<polygon "), g.m.num_triangles());
  EXPECT_NE(s.find("stroke=\"#303030\""), std::string::npos);  // a small mesh gets edge strokes
  // Each triangle filled by the ramp colour of its smallest angle (all near 45 degrees here).
  std::map<std::string, size_t> expect_fill;
  for (uint32_t t = 0; t < g.m.num_triangles(); ++t) {
    const Rgb c = min_angle_colour(
        shape(g.m.points[g.m.v(t, 0)], g.m.points[g.m.v(t, 1)], g.m.points[g.m.v(t, 2)]).min_angle_deg());
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", c.r, c.g, c.b);
    ++expect_fill[std::string("fill=\"") + hex + "\""];
  }
  for (const auto& [attr, n] : expect_fill) EXPECT_EQ(count(s, attr), n) << attr;
  EXPECT_NE(s.find("linearGradient"), std::string::npos);
  // One 'M' per subsegment: the boundary of the outer rectangle minus the cut-out quarter's sides.
  const size_t d = s.find(" d=\"");
  ASSERT_NE(d, std::string::npos);
  const std::string path_d = s.substr(d, s.find('"', d + 4) - d);
  EXPECT_EQ(count(path_d, "M"), 5u + 3 + 3 + 5);  // bottom, right side below the cut, top left of it, left

  // Tiny triangles on screen: strokes left out.
  Grid fine(30);
  o.width_px = 100;
  write_svg(path("fine.svg"), fine.m, o);
  const std::string f = slurp(path("fine.svg"));
  EXPECT_EQ(count(f, "<polygon "), fine.m.num_triangles());
  EXPECT_EQ(f.find("stroke=\"#303030\""), std::string::npos);
}

TEST(MinAngleColour, RampEnds) {
  EXPECT_EQ(min_angle_colour(0), (Rgb{165, 0, 38}));
  EXPECT_EQ(min_angle_colour(std::nan("")), min_angle_colour(0));
  EXPECT_EQ(min_angle_colour(60), (Rgb{44, 123, 182}));
  EXPECT_EQ(min_angle_colour(75), min_angle_colour(60));
  const Rgb y = min_angle_colour(30);
  EXPECT_GT(y.r, 200);
  EXPECT_GT(y.g, 200);  // yellow in the middle
}

// ---- PNG ----------------------------------------------------------------------------------------------------

// A decoder for exactly what write_png produces (8-bit palette, stored deflate blocks, filter 0), checking every
// CRC and the Adler-32 on the way. Written independently of the encoder.
struct DecodedPng {
  int w = 0, h = 0;
  std::vector<Rgb> pal;
  std::vector<uint8_t> idx;
  Rgb at(int x, int y) const { return pal.at(idx.at(size_t(y) * w + x)); }
};

uint32_t be32(const std::string& s, size_t p) {
  return uint32_t(uint8_t(s[p])) << 24 | uint32_t(uint8_t(s[p + 1])) << 16 | uint32_t(uint8_t(s[p + 2])) << 8 |
         uint8_t(s[p + 3]);
}

uint32_t bitwise_crc(const std::string& s, size_t p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= uint8_t(s[p + i]);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1)));
  }
  return ~c;
}

bool decode_png(const std::string& s, DecodedPng& out, std::string& why) {
  if (s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return why = "signature", false;
  std::string z;
  bool end = false;
  for (size_t p = 8; p + 12 <= s.size() && !end;) {
    const uint32_t len = be32(s, p);
    const std::string type = s.substr(p + 4, 4);
    if (p + 12 + len > s.size()) return why = "truncated chunk", false;
    if (bitwise_crc(s, p + 4, 4 + len) != be32(s, p + 8 + len)) return why = "crc of " + type, false;
    const std::string data = s.substr(p + 8, len);
    if (type == "IHDR") {
      out.w = int(be32(data, 0)), out.h = int(be32(data, 4));
      if (data[8] != 8 || data[9] != 3 || data[12] != 0) return why = "unexpected IHDR", false;
    } else if (type == "PLTE") {
      for (size_t i = 0; i + 2 < data.size(); i += 3) out.pal.push_back({uint8_t(data[i]), uint8_t(data[i + 1]), uint8_t(data[i + 2])});
    } else if (type == "IDAT") {
      z += data;
    } else if (type == "IEND") {
      end = true;
    }
    p += 12 + len;
  }
  if (!end) return why = "no IEND", false;
  if (z.size() < 6 || ((uint8_t(z[0]) << 8) | uint8_t(z[1])) % 31 != 0) return why = "zlib header", false;
  std::string raw;
  size_t p = 2;
  for (bool last = false; !last;) {
    if (p + 5 > z.size()) return why = "deflate truncated", false;
    const uint8_t hdr = uint8_t(z[p]);
    if ((hdr >> 1) != 0) return why = "not a stored block", false;
    last = hdr & 1;
    const uint32_t n = uint8_t(z[p + 1]) | uint8_t(z[p + 2]) << 8, nn = uint8_t(z[p + 3]) | uint8_t(z[p + 4]) << 8;
    if ((n ^ nn) != 0xFFFF) return why = "LEN/NLEN", false;
    raw += z.substr(p + 5, n);
    p += 5 + n;
  }
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  if (p + 4 > z.size() || be32(z, p) != ((b << 16) | a)) return why = "adler32", false;
  if (raw.size() != size_t(out.w + 1) * out.h) return why = "image size", false;
  for (int y = 0; y < out.h; ++y) {
    if (raw[size_t(y) * (out.w + 1)] != 0) return why = "filter byte", false;
    out.idx.insert(out.idx.end(), raw.begin() + size_t(y) * (out.w + 1) + 1, raw.begin() + size_t(y + 1) * (out.w + 1));
  }
  for (uint8_t i : out.idx)
    if (i >= out.pal.size()) return why = "index beyond palette", false;
  return true;
}

TEST_F(WritersTest, PngDecodesWithMeshInsideAndBackgroundOutside) {
  // An L-shaped domain over [x0, x0 + 8h]^2 whose upper right quarter is empty.
  Grid g(8, /*skip_quadrant=*/true);
  SvgOptions o;
  o.width_px = 300;
  o.draw_edges = false;
  write_png(path("l.png"), g.m, o);
  DecodedPng img;
  std::string why;
  ASSERT_TRUE(decode_png(slurp(path("l.png")), img, why)) << why;
  EXPECT_EQ(img.w, 300);
  // The frame: margin max(8, w/100) = 8, the square domain fills 284 x 284 pixels.
  const int margin = 8, inner = 284;
  EXPECT_GE(img.h, margin + inner + margin);
  const Rgb white{255, 255, 255}, black{0, 0, 0}, fill = min_angle_colour(45);
  auto world = [&](double u, double v) {  // (u, v) in [0, 1]^2 of the domain -> pixel
    return std::pair<int, int>{margin + int(u * inner), margin + int((1 - v) * inner)};
  };
  auto [ix, iy] = world(0.2, 0.3);
  EXPECT_EQ(img.at(ix, iy), fill);
  auto [ox, oy] = world(0.8, 0.8);  // the missing quarter
  EXPECT_EQ(img.at(ox, oy), white);
  EXPECT_EQ(img.at(2, 2), white);  // margin
  auto [sx, sy] = world(0.3, 0.0);  // bottom side: a segment, drawn black
  bool black_near = false;
  for (int dy = -2; dy <= 2; ++dy) black_near |= img.at(sx, sy + dy) == black;
  EXPECT_TRUE(black_near);
  // Every pixel well inside the lower half is mesh-coloured (no gaps between triangles).
  for (int y = margin + inner / 2 + 3; y < margin + inner - 3; ++y)
    for (int x = margin + 3; x < margin + inner - 3; ++x) ASSERT_EQ(img.at(x, y), fill) << x << "," << y;

  // imagemagick agrees it is a PNG, when it is installed.
  if (std::system("command -v convert >/dev/null 2>&1") == 0) {
    const std::string cmd = "convert '" + path("l.png") + "' info: > '" + path("info.txt") + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(path("info.txt"));
    EXPECT_NE(slurp(path("info.txt")).find("PNG 300x"), std::string::npos) << slurp(path("info.txt"));
  }
}

TEST_F(WritersTest, PngOfSubPixelTrianglesHasNoGaps) {
  // 60 x 60 cells on 100 pixels: every triangle is smaller than a pixel, the fill must still be solid.
  Grid g(60);
  SvgOptions o;
  o.width_px = 100;
  o.legend = false;
  write_png(path("fine.png"), g.m, o);
  DecodedPng img;
  std::string why;
  ASSERT_TRUE(decode_png(slurp(path("fine.png")), img, why)) << why;
  const int margin = 8, inner = 84;
  EXPECT_EQ(img.h, margin + inner + margin);
  const Rgb fill = min_angle_colour(45);
  for (int y = margin + 3; y < margin + inner - 3; ++y)
    for (int x = margin + 3; x < margin + inner - 3; ++x) ASSERT_EQ(img.at(x, y), fill) << x << "," << y;
}

TEST_F(WritersTest, PngDrawsEdgesOfLargeTriangles) {
  Square s;
  SvgOptions o;
  o.width_px = 200;
  o.legend = false;
  write_png(path("sq.png"), s.m, o);
  DecodedPng img;
  std::string why;
  ASSERT_TRUE(decode_png(slurp(path("sq.png")), img, why)) << why;
  // Along the diagonal (an interior edge) pixels are darker than the fill; off it they are the fill.
  const int margin = 8, inner = 184;
  const Rgb fill = min_angle_colour(45);
  const int c = margin + inner / 2;
  const Rgb on = img.at(c - 1, c);  // centre (99.5, 100.5): on the diagonal x + y = 200
  EXPECT_LT(int(on.r) + on.g + on.b, int(fill.r) + fill.g + fill.b);
  EXPECT_EQ(img.at(c + 20, c), fill);
}

// ---- stats JSON ---------------------------------------------------------------------------------------------

// A strict little JSON validator (RFC 8259 grammar, no extensions): enough to prove the file parses.
struct JsonCheck {
  const std::string& s;
  size_t p = 0;
  void ws() {
    while (p < s.size() && (s[p] == ' ' || s[p] == '\n' || s[p] == '\t' || s[p] == '\r')) ++p;
  }
  bool lit(const char* w) {
    const size_t n = std::strlen(w);
    if (s.compare(p, n, w) != 0) return false;
    p += n;
    return true;
  }
  bool str() {
    if (s[p] != '"') return false;
    for (++p; p < s.size(); ++p) {
      const unsigned char c = s[p];
      if (c == '"') return ++p, true;
      if (c < 0x20) return false;
      if (c == '\\') {
        ++p;
        if (p >= s.size() || std::string("\"\\/bfnrtu").find(s[p]) == std::string::npos) return false;
        if (s[p] == 'u') {
          for (int k = 0; k < 4; ++k)
            if (!std::isxdigit(static_cast<unsigned char>(s[++p]))) return false;
        }
      }
    }
    return false;
  }
  bool num() {
    const size_t b = p;
    if (s[p] == '-') ++p;
    if (p < s.size() && s[p] == '0') ++p;
    else if (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p])))
      while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) ++p;
    else return false;
    if (p < s.size() && s[p] == '.') {
      if (!std::isdigit(static_cast<unsigned char>(s[++p]))) return false;
      while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) ++p;
    }
    if (p < s.size() && (s[p] == 'e' || s[p] == 'E')) {
      ++p;
      if (s[p] == '+' || s[p] == '-') ++p;
      if (!std::isdigit(static_cast<unsigned char>(s[p]))) return false;
      while (p < s.size() && std::isdigit(static_cast<unsigned char>(s[p]))) ++p;
    }
    return p > b;
  }
  bool value() {
    ws();
    if (p >= s.size()) return false;
    bool ok;
    if (s[p] == '{') {
      ++p, ws();
      ok = true;
      if (s[p] == '}') ++p;
      else
        for (;;) {
          ws();
          if (!str()) return false;
          ws();
          if (s[p++] != ':' || !value()) return false;
          ws();
          if (s[p] == ',') { ++p; continue; }
          if (s[p++] != '}') return false;
          break;
        }
    } else if (s[p] == '[') {
      ++p, ws();
      ok = true;
      if (s[p] == ']') ++p;
      else
        for (;;) {
          if (!value()) return false;
          ws();
          if (s[p] == ',') { ++p; continue; }
          if (s[p++] != ']') return false;
          break;
        }
    } else if (s[p] == '"') {
      ok = str();
    } else {
      ok = lit("true") || lit("false") || lit("null") || num();
    }
    ws();
    return ok;
  }
  bool document() { return value() && p == s.size(); }
};

TEST_F(WritersTest, StatsJsonIsValidAndComplete) {
  Grid g(4);
  RefineReport r;
  r.stop = StopReason::kSteinerCap;
  r.stop_message = "cap \"-S\" reached\n\tafter\x01 tab";
  r.iterations = 2;
  r.steiner_points = 7;
  r.seconds_total = 0.25;
  IterationStats a;
  a.iteration = 0;
  a.segment_phase = true;
  a.candidates = 5, a.winners = 3, a.flips = 4, a.triangles = 20, a.poor = 2, a.worst_ratio = 1.5;
  IterationStats b = a;
  b.iteration = 1;
  b.segment_phase = false;
  b.worst_ratio = std::numeric_limits<double>::quiet_NaN();
  b.seconds_flip = std::numeric_limits<double>::infinity();
  r.per_iteration = {a, b};
  RefineOptions o;
  o.quality = true;
  write_stats_json(path("s.json"), g.m, r, o, "cpu", "in\\dir/\"x\".poly", 0.5, 0.125, 0.0625);
  const std::string s = slurp(path("s.json"));
  JsonCheck check{s};
  EXPECT_TRUE(check.document()) << "invalid JSON near byte " << check.p << ":\n" << s;
  EXPECT_EQ(s.find("nan"), std::string::npos);
  EXPECT_EQ(s.find("inf"), std::string::npos);
  EXPECT_NE(s.find("\"stop\": \"steiner-cap\""), std::string::npos);
  EXPECT_NE(s.find("\\\"-S\\\" reached\\n\\tafter\\u0001 tab"), std::string::npos);
  EXPECT_NE(s.find("\"input\": \"in\\\\dir/\\\"x\\\".poly\""), std::string::npos);
  EXPECT_NE(s.find("\"triangles\": 32"), std::string::npos);
  EXPECT_NE(s.find("\"vertices\": " + std::to_string(g.m.num_vertices())), std::string::npos);
  EXPECT_NE(s.find("\"subsegments\": 16"), std::string::npos);
  EXPECT_NE(s.find("\"worst_ratio\": null"), std::string::npos);
  EXPECT_NE(s.find("\"seconds_flip\": null"), std::string::npos);
  EXPECT_NE(s.find("\"triangulate\": 0.125"), std::string::npos);
  EXPECT_EQ(count(s, "\"segment_phase\""), 2u);
  // All 32 triangles have a 45-degree smallest angle: bin [40, 50).
  std::string compact;
  for (char c : s)
    if (c != ' ' && c != '\n') compact += c;
  EXPECT_NE(compact.find("\"min_angle_histogram\":[0,0,0,0,32,0]"), std::string::npos) << compact;
  const std::string key = "\"quality\":{\"min_angle_deg\":";
  const size_t at = compact.find(key);
  ASSERT_NE(at, std::string::npos) << compact;
  EXPECT_NEAR(std::stod(compact.substr(at + key.size())), 45.0, 1e-9);

  // An empty mesh still gives valid JSON (its measures are null).
  write_stats_json(path("e.json"), Mesh{}, RefineReport{}, o, "cpu", "", 0, 0, 0);
  const std::string e = slurp(path("e.json"));
  JsonCheck check_e{e};
  EXPECT_TRUE(check_e.document()) << e;
  EXPECT_NE(e.find("\"mean_quality\": null"), std::string::npos);
}

TEST_F(WritersTest, UnwritablePathIsAnInputError) {
  Square s;
  EXPECT_THROW(write_triangle_files(path("no/such/dir/x"), s.m, s.in, {}), InputError);
  EXPECT_THROW(write_vtu(path("no/such/dir/x.vtu"), s.m, nullptr), InputError);
  EXPECT_THROW(write_png(path("no/such/dir/x.png"), s.m, {}), InputError);
}

}  // namespace
}  // namespace gdmr
