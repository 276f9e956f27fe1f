// Output formats: Triangle files, VTU, SVG, PNG and the stats JSON, written from hand-built meshes and read back.
#include "writers_fixture.h"

namespace gdmr {
namespace {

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
  VtuOptions text;
  text.ascii = true;  // the same arrays as the binary default, readable here; meshio reads the binary one
  write_vtu(path("g.vtu"), g.m, &g.in, text);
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
  EXPECT_EQ(r[0], "0");  // the region attribute: 0 outside every region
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

}  // namespace
}  // namespace gdmr
