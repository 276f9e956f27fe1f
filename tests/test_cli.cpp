// The gdmr program end to end: runs the built binary (GDMR_CLI_PATH) on the bundled assets and on broken files
// in a fresh temporary directory, and checks exit statuses, messages and the files it writes (read back with the
// engine's own reader, so counts and bounds are verified on what actually landed on disk).
#include <gtest/gtest.h>

#include "file_records.h"
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "check/quality_stats.h"
#include "core/geometry.h"
#include "io/mesh_reader.h"

namespace gdmr {
namespace {

namespace fs = std::filesystem;

const std::string kAssets = GDMR_ASSETS_DIR;
const std::string kData = GDMR_TEST_DATA_DIR;

std::string slurp(const std::string& p) { return testing_files::slurp(p); }
std::vector<std::vector<std::string>> records(const std::string& p) { return testing_files::records(p); }

// The first number of a file's header line: the item count of .node, .ele, .edge and .neigh files.
long header_count(const fs::path& p) {
  const auto r = records(p);
  return r.empty() ? -1 : std::stol(r[0][0]);
}

struct CliRun {
  int status = -1;
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("gdmr_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Runs gdmr with `args` (already shell-quoted where needed), capturing stdout and stderr separately.
  CliRun gdmr(const std::string& args) const {
    const fs::path o = dir_ / "_stdout", e = dir_ / "_stderr";
    const std::string cmd =
        "'" + std::string(GDMR_CLI_PATH) + "' " + args + " >'" + o.string() + "' 2>'" + e.string() + "'";
    const int rc = std::system(cmd.c_str());
    CliRun r;
    r.status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(o);
    r.err = slurp(e);
    fs::remove(o);
    fs::remove(e);
    return r;
  }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
  fs::path dir_;
};

std::string q(const std::string& s) { return "'" + s + "'"; }

TEST_F(CliTest, KeyQuality30WritesTriangleFilesThatMeetTheBound) {
  const CliRun r = gdmr("-pq30 --output " + q(path("key.1")) + " " + q(kAssets + "/key.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no warnings, and a run this short prints no progress lines
  const Mesh m = read_triangle_mesh(path("key.1.node"), path("key.1.ele"));
  EXPECT_EQ(header_count(path("key.1.node")), static_cast<long>(m.num_vertices()));
  EXPECT_EQ(header_count(path("key.1.ele")), static_cast<long>(m.num_triangles()));
  EXPECT_GT(m.num_vertices(), 55u);  // Steiner points were added to the 55 input vertices
  EXPECT_GE(quality_stats(m).min_angle_deg, 30.0 - 1e-9);
  // The .poly lists the subsegments; the summary's counts match the files.
  const auto poly = records(path("key.1.poly"));
  ASSERT_GE(poly.size(), 2u);
  EXPECT_EQ(poly[0][0], "0");  // no vertices in the .poly: they are in the .node
  EXPECT_NE(r.out.find(std::to_string(m.num_triangles()) + " triangles, " + std::to_string(m.num_vertices()) +
                       " vertices"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(poly[1][0] + " subsegments"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("converged"), std::string::npos) << r.out;
}

TEST_F(CliTest, OutputNamesFollowTriangleIterationNumbers) {
  fs::copy_file(kAssets + "/key.poly", dir_ / "key.poly");
  CliRun r = gdmr("-pq30 " + q(path("key.poly")));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* ext : {".node", ".ele", ".poly"}) EXPECT_TRUE(fs::exists(path(std::string("key.1") + ext))) << ext;
  EXPECT_FALSE(fs::exists(path("key.1.edge")));   // only with -e
  EXPECT_FALSE(fs::exists(path("key.1.neigh")));  // only with -n
  // Meshing the output again gives iteration 2; the same vertices and subsegments give as many triangles.
  r = gdmr("-p " + q(path("key.1.poly")));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(header_count(path("key.2.ele")), header_count(path("key.1.ele")));
  EXPECT_EQ(header_count(path("key.2.node")), header_count(path("key.1.node")));
}

TEST_F(CliTest, PlateWithAllOutputsAndCheck) {
  const CliRun r = gdmr("-pq30a0.01 --check --output " + q(path("plate.1")) + " --stats " + q(path("plate.json")) +
                     " --svg " + q(path("plate.svg")) + " --png " + q(path("plate.png")) + " --vtu " +
                     q(path("plate.vtu")) + " " + q(kAssets + "/plate_with_hole.poly"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("check        ok"), std::string::npos) << r.out;
  const Mesh m = read_triangle_mesh(path("plate.1.node"), path("plate.1.ele"));
  const QualityStats qs = quality_stats(m);
  EXPECT_GE(qs.min_angle_deg, 30.0 - 1e-9);
  EXPECT_LE(qs.max_area, 0.01 * (1 + 1e-9));
  const std::string n = std::to_string(m.num_triangles());
  EXPECT_NE(slurp(path("plate.json")).find("\"triangles\": " + n), std::string::npos);
  EXPECT_NE(slurp(path("plate.vtu")).find("NumberOfCells=\"" + n + "\""), std::string::npos);
  EXPECT_EQ(slurp(path("plate.svg")).rfind("<svg", 0), 0u);
  EXPECT_EQ(slurp(path("plate.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_F(CliTest, ZeroBasedEdgesAndNeighbours) {
  const CliRun r = gdmr("-pzen --output " + q(path("k")) + " " + q(kAssets + "/key.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto node = records(path("k.node")), ele = records(path("k.ele"));
  const auto edge = records(path("k.edge")), neigh = records(path("k.neigh"));
  ASSERT_GE(node.size(), 2u);
  EXPECT_EQ(node[1][0], "0");
  EXPECT_EQ(ele[1][0], "0");
  const long t = std::stol(ele[0][0]);
  EXPECT_EQ(std::stol(neigh[0][0]), t);
  ASSERT_EQ(static_cast<long>(neigh.size()), t + 1);
  // Every edge is shared by two triangles except the boundary ones: E = (3T + B) / 2, with B the -1 entries.
  long boundary = 0;
  for (size_t i = 1; i < neigh.size(); ++i)
    for (size_t j = 1; j < neigh[i].size(); ++j) boundary += neigh[i][j] == "-1";
  EXPECT_EQ(std::stol(edge[0][0]), (3 * t + boundary) / 2);
  // key.poly has boundary segments only (markers 1 and 2), so the marked edges are exactly the boundary.
  long marked = 0;
  for (size_t i = 1; i < edge.size(); ++i) marked += edge[i].size() > 3 && edge[i][3] != "0";
  EXPECT_EQ(marked, boundary);
}

TEST_F(CliTest, NodeFileIsTriangulatedOverItsConvexHull) {
  write("pts.node", "5 2 0 0\n1 0 0\n2 4 0\n3 4 4\n4 0 4\n5 1 2\n");
  // No suffix and no -p: Triangle reads name.node.
  CliRun r = gdmr(q(path("pts")));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(header_count(path("pts.1.ele")), 2 * 5 - 2 - 4);  // 2n - 2 - (hull vertices)
  EXPECT_FALSE(fs::exists(path("pts.1.poly")));             // Triangle writes a .poly only for -p or -c
  r = gdmr("-cq30 --check " + q(path("pts.node")));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(path("pts.1.poly")));
  EXPECT_GE(quality_stats(read_triangle_mesh(path("pts.1.node"), path("pts.1.ele"))).min_angle_deg, 30.0 - 1e-9);
}

TEST_F(CliTest, RegionalAttributesAndAreas) {
  // A square cut by its diagonal: region 1 (below) must have triangles of area <= 0.5, region 2 has no bound.
  write("two.poly",
        "4 2 0 0\n1 0 0\n2 10 0\n3 10 10\n4 0 10\n"
        "5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 1 3\n"
        "0\n"
        "2\n1 8 2 1 0.5\n2 2 8 2\n");
  const CliRun r = gdmr("-pAaq --check " + q(path("two.poly")));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto ele = records(path("two.1.ele"));
  ASSERT_EQ(ele[0].size(), 3u);
  EXPECT_EQ(ele[0][2], "1");  // one attribute per triangle
  const Mesh m = read_triangle_mesh(path("two.1.node"), path("two.1.ele"));
  int in_1 = 0, in_2 = 0;
  for (size_t i = 1; i < ele.size(); ++i) {
    const uint32_t t = static_cast<uint32_t>(i - 1);
    const double area = 0.5 * area2(m.points[m.v(t, 0)], m.points[m.v(t, 1)], m.points[m.v(t, 2)]);
    const double attr = std::stod(ele[i][4]);
    if (attr == 1) {
      ++in_1;
      EXPECT_LE(area, 0.5 * (1 + 1e-9)) << "triangle " << t;
    } else {
      EXPECT_EQ(attr, 2) << "triangle " << t;
      ++in_2;
    }
  }
  EXPECT_GE(in_1, 100);  // 50 / 0.5
  EXPECT_GT(in_2, 0);
}

TEST_F(CliTest, BadInputNamesFileAndLine) {
  const std::string bad = kData + "/bad/not_a_number.node";
  CliRun r = gdmr(q(bad) + " --output " + q(path("x")));
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("gdmr: " + bad + ":4: ", 0), 0u) << r.err;
  EXPECT_EQ(r.out, "");
  const std::string crossing = kData + "/bad/crossing.poly";
  r = gdmr("-pq --strict-segments " + q(crossing) + " --output " + q(path("x")));
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("gdmr: " + crossing + ":9: ", 0), 0u) << r.err;
  // Without --strict-segments it is meshed as Triangle does, the crossing split, with a warning naming both.
  r = gdmr("-pq -NEP " + q(crossing) + " --output " + q(path("y")));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("gdmr: warning: " + crossing + ":9: segment 2 crosses segment 4 (" + crossing + ":11)"),
            std::string::npos)
      << r.err;
  r = gdmr(q(path("missing.poly")));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing.poly: cannot open"), std::string::npos) << r.err;
  // An output that cannot be written is reported the same way.
  r = gdmr("-p --output " + q(path("no/such/dir/x")) + " " + q(kAssets + "/key.poly"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no/such/dir/x"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("x.node")));
}

TEST_F(CliTest, UsageErrorsExitTwo) {
  const std::string key = q(kAssets + "/key.poly") + " --output " + q(path("k"));
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"-pk " + key, "unknown switch -k"},
           {"-pu " + key, "not supported"},
           {q(kAssets + "/key.ele"), "needs -r"},
           {"--backend metal -p " + key, "unknown backend 'metal'"},
           {"--backend vulkan --device 99 -p " + key, "vulkan: "},
           {"--backend opencl -p " + key, "unknown backend"},
           {"-pq70 " + key, "below 60 degrees"},
           {"-pa0 " + key, "greater than zero"},
           {"-pq3x0 " + key, "unknown switch -x"},
           {"--frobnicate " + key, "unknown option --frobnicate"},
           {"--mean-quality " + key, "is not a number"},
           {"-pq", "no input file"},
           {key + " " + q(kAssets + "/guitar.poly"), "more than one input file"},
       }) {
    const CliRun r = gdmr(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err.rfind("gdmr: ", 0), 0u) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(path("k.node")));  // nothing was written
}

// A cap that stops refinement before the bounds hold writes no mesh (exit 6) unless --partial asks for the mesh
// so far, which then says in its files that it does not meet the bounds. The stats record is written either way.
TEST_F(CliTest, SteinerCapWritesNoMeshWithoutPartial) {
  const CliRun r = gdmr("-pq30S10 --check --stats " + q(path("k.json")) + " --vtu " + q(path("k.vtu")) + " --output " +
                        q(path("k")) + " " + q(kAssets + "/key.poly"));
  ASSERT_EQ(r.status, 6) << r.out << r.err;
  EXPECT_NE(r.out.find("Steiner point cap of 10 reached"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("gdmr: refinement stopped before meeting the requested bounds (Steiner point cap of 10 "
                       "reached): no mesh is written; --partial writes the mesh so far"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("check        ok"), std::string::npos) << r.out;  // the mesh in memory is still valid
  for (const char* ext : {".node", ".ele", ".poly", ".vtu"}) EXPECT_FALSE(fs::exists(path(std::string("k") + ext))) << ext;
  const std::string stats = slurp(path("k.json"));
  EXPECT_NE(stats.find("\"stop\": \"steiner-cap\""), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"meets_bounds\": false"), std::string::npos) << stats;
}

TEST_F(CliTest, SteinerCapWithPartialWritesTheMarkedMeshSoFar) {
  const CliRun r = gdmr("-pq30S10 --partial --check --stats " + q(path("k.json")) + " --output " + q(path("k")) + " " +
                        q(kAssets + "/key.poly"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("Steiner point cap of 10 reached"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("marked as not meeting the requested bounds"), std::string::npos) << r.out;
  EXPECT_EQ(header_count(path("k.node")), 55 + 10);
  EXPECT_GT(header_count(path("k.ele")), 0);
  EXPECT_TRUE(fs::exists(path("k.poly")));
  const std::string mark = "# gdmr: this mesh does not meet the requested bounds: Steiner point cap of 10 reached\n";
  for (const char* ext : {".node", ".ele"}) {
    const std::string text = slurp(path(std::string("k") + ext));
    EXPECT_EQ(text.substr(text.find('\n') + 1, mark.size()), mark) << ext;  // the line after the header
  }
  EXPECT_NE(slurp(path("k.json")).find("\"meets_bounds\": false"), std::string::npos);
  // A run that meets its bounds carries no mark.
  const CliRun ok = gdmr("-pq30 --stats " + q(path("ok.json")) + " --output " + q(path("ok")) + " " +
                         q(kAssets + "/key.poly"));
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(slurp(path("ok.node")).find('#'), std::string::npos);
  EXPECT_NE(slurp(path("ok.json")).find("\"meets_bounds\": true"), std::string::npos);
}

// Coordinates of 1e-300 through the whole program: meshed in a scaled frame, checked, and written back with the
// input vertices exactly as read. Features a few ulps wide at 1e9 cannot meet the bounds: exit 6, said clearly.
TEST_F(CliTest, TinyCoordinatesAndFeaturesBelowDoublePrecision) {
  write("tiny.poly",
        "4 2 0 0\n1 0 0\n2 4e-300 0\n3 4e-300 1.000000000000001e-300\n4 0 1e-300\n"
        "4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n");
  CliRun r = gdmr("-pq33 --check --output " + q(path("tiny.1")) + " " + q(path("tiny.poly")));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("check        ok: valid, Delaunay"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("min angle 3"), std::string::npos) << r.out;  // 33.xx: measured in the frame, not NaN
  const Mesh m = read_triangle_mesh(path("tiny.1.node"), path("tiny.1.ele"));
  ASSERT_GT(m.num_vertices(), 4u);
  EXPECT_EQ(m.points[1].x, 4e-300);
  EXPECT_EQ(m.points[2].y, 1.000000000000001e-300);
  EXPECT_EQ(m.points[3].y, 1e-300);
  // A 3 x 2 rectangle with a hole, turned, with features of 3e-7 at 1e9: about 2.5 units in the last place.
  write("ulps.poly",
        "8 2 0 0\n0 1000000000.0 1000000000.0\n1 1000000000.0000008 1000000000.0000005\n"
        "2 1000000000.0000005 1000000000.000001\n3 999999999.9999998 1000000000.0000005\n"
        "4 1000000000.0000002 1000000000.0000002\n5 1000000000.0000005 1000000000.0000005\n"
        "6 1000000000.0000004 1000000000.0000007\n7 1000000000.0 1000000000.0000006\n"
        "8 0\n0 0 1\n1 1 2\n2 2 3\n3 3 0\n4 4 5\n5 5 6\n6 6 7\n7 7 4\n"
        "1\n0 1000000000.0000002 1000000000.0000005\n");
  r = gdmr("-pq30 --output " + q(path("ulps.1")) + " " + q(path("ulps.poly")));
  EXPECT_EQ(r.status, 6) << r.out << r.err;
  EXPECT_NE(r.err.find("poor triangles left that no insertion can fix): no mesh is written"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("cannot be placed in doubles"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("ulps.1.node")));
}

TEST_F(CliTest, IterationCapFollowsTheSameRule) {
  CliRun r = gdmr("-pq30 --max-iterations 2 --output " + q(path("k")) + " " + q(kAssets + "/key.poly"));
  EXPECT_EQ(r.status, 6) << r.out << r.err;
  EXPECT_NE(r.err.find("iteration cap of 2 reached"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("k.node")));
  r = gdmr("-pq30 --max-iterations 2 --partial -Q --output " + q(path("k")) + " " + q(kAssets + "/key.poly"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out + r.err, "");
  EXPECT_NE(slurp(path("k.node")).find("# gdmr: this mesh does not meet the requested bounds: iteration cap of 2 reached"),
            std::string::npos);
  // A cap that is not reached changes nothing.
  r = gdmr("-pq30 --max-iterations 1000 -S100000 -Q --output " + q(path("k2")) + " " + q(kAssets + "/key.poly"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(path("k2.node")).find('#'), std::string::npos);
}

TEST_F(CliTest, QuietPrintsNothing) {
  const CliRun r = gdmr("-pq30Q --check --output " + q(path("k")) + " " + q(kData + "/good/repairs.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(path("k.ele")));
}

TEST_F(CliTest, WarningsAndNotesAreReported) {
  // repairs.poly has a duplicate vertex, a duplicate segment and a vertex on a segment: repaired with warnings.
  CliRun r = gdmr("-p --output " + q(path("r")) + " " + q(kData + "/good/repairs.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("gdmr: warning: "), std::string::npos) << r.err;
  // Small input angles: the skinny triangles there are left alone and the summary says so.
  r = gdmr("-pq25 --check --output " + q(path("s")) + " " + q(kAssets + "/small_angles.poly"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("small input angles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("exempt"), std::string::npos) << r.out;
}

TEST_F(CliTest, ConformingDelaunayPassesTheConformingCheck) {
  const CliRun r = gdmr("-pD --check --output " + q(path("d")) + " " + q(kAssets + "/small_angles.poly"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("Delaunay (conforming)"), std::string::npos) << r.out;
}

// With a pure angle bound the graded order is the default; --worst-first brings back the worst-first order. Both
// meet the bound (--check); the graded mesh is the smaller one at -q34 (docs/CLI.md, "The order poor triangles are
// refined in"), and the stats say which order ran.
TEST_F(CliTest, WorstFirstSwitchesTheOrderOff) {
  const CliRun graded = gdmr("-pq34 --check --stats " + q(path("g.json")) + " --output " + q(path("g")) + " " +
                             q(kAssets + "/airfoil.poly"));
  const CliRun worst = gdmr("-pq34 --worst-first --check --stats " + q(path("w.json")) + " --output " + q(path("w")) +
                            " " + q(kAssets + "/airfoil.poly"));
  ASSERT_EQ(graded.status, 0) << graded.err;
  ASSERT_EQ(worst.status, 0) << worst.err;
  const Mesh g = read_triangle_mesh(path("g.node"), path("g.ele"));
  const Mesh w = read_triangle_mesh(path("w.node"), path("w.ele"));
  EXPECT_GE(quality_stats(g).min_angle_deg, 34.0 - 1e-9);
  EXPECT_GE(quality_stats(w).min_angle_deg, 34.0 - 1e-9);
  EXPECT_LT(g.num_triangles(), w.num_triangles());
  auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_NE(slurp(path("g.json")).find("\"graded_order\": true"), std::string::npos);
  EXPECT_NE(slurp(path("w.json")).find("\"graded_order\": false"), std::string::npos);
  // An area bound keeps the worst-first order.
  const CliRun area = gdmr("-pq34a0.01 -Q --stats " + q(path("a.json")) + " --output " + q(path("a")) + " " +
                           q(kAssets + "/airfoil.poly"));
  ASSERT_EQ(area.status, 0) << area.err;
  EXPECT_NE(slurp(path("a.json")).find("\"graded_order\": false"), std::string::npos);
}

// The coarsening (docs/CLI.md, "Coarsening"): on by default with an angle bound alone, said in the summary and the
// stats; --no-coarsen keeps every Steiner point; --coarsen runs it with an area bound too. Every mesh meets the
// bounds (--check).
TEST_F(CliTest, CoarseningSwitches) {
  auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string guitar = q(kAssets + "/guitar.poly");
  const CliRun on = gdmr("-pq32 --check --stats " + q(path("on.json")) + " --output " + q(path("on")) + " " + guitar);
  const CliRun off = gdmr("-pq32 --no-coarsen --check --stats " + q(path("off.json")) + " --output " + q(path("off")) +
                          " " + guitar);
  ASSERT_EQ(on.status, 0) << on.err;
  ASSERT_EQ(off.status, 0) << off.err;
  const Mesh a = read_triangle_mesh(path("on.node"), path("on.ele"));
  const Mesh b = read_triangle_mesh(path("off.node"), path("off.ele"));
  EXPECT_LT(a.num_triangles(), b.num_triangles());
  EXPECT_NE(on.out.find("coarsen      "), std::string::npos) << on.out;
  EXPECT_NE(on.out.find(std::to_string(b.num_triangles()) + " -> " + std::to_string(a.num_triangles()) + " triangles"),
            std::string::npos)
      << on.out;
  EXPECT_EQ(off.out.find("coarsen      "), std::string::npos) << off.out;
  EXPECT_NE(slurp(path("on.json")).find("\"triangles_after\": " + std::to_string(a.num_triangles())), std::string::npos);
  EXPECT_NE(slurp(path("off.json")).find("\"ran\": false"), std::string::npos);
  const CliRun area = gdmr("-pq30a0.5 --coarsen --check --output " + q(path("ar")) + " " + guitar);
  ASSERT_EQ(area.status, 0) << area.err;
  EXPECT_NE(area.out.find("coarsen      "), std::string::npos) << area.out;
  EXPECT_NE(area.out.find("area bounds met"), std::string::npos) << area.out;
}

TEST_F(CliTest, VerboseHelpAndVersion) {
  CliRun r = gdmr("-pq30V --output " + q(path("k")) + " " + q(kAssets + "/key.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("phases"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("histogram"), std::string::npos) << r.out;
  r = gdmr("-h");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("usage: gdmr"), std::string::npos);
  r = gdmr("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("gdmr ", 0), 0u);
}

}  // namespace
}  // namespace gdmr

namespace gdmr {
namespace {

// A GPU memory budget stops the run like a cap (exit 6, a clear message) before anything is allocated past it;
// --partial writes the mesh of the last completed iteration, which is a valid, Delaunay, conforming mesh.
TEST_F(CliTest, GpuMemoryBudgetStopsWithAClearMessage) {
  const CliRun r = gdmr("-pq30a1 --backend vulkan --gpu-memory 4 --output " + q(path("ls.1")) + " " +
                        q(kAssets + "/lake_superior.poly"));
  if (r.status == 2 && r.err.find("vulkan:") != std::string::npos) GTEST_SKIP() << "no Vulkan device: " << r.err;
  EXPECT_EQ(r.status, 6) << r.err;
  EXPECT_NE(r.err.find("GPU memory budget of 4.0 MiB exceeded: growing "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("STOPPED EARLY: GPU memory budget"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("ls.1.node")));
  const CliRun p = gdmr("-pq30a1 --backend vulkan --gpu-memory 4 --partial --check --output " + q(path("ls.p")) + " " +
                        q(kAssets + "/lake_superior.poly"));
  EXPECT_EQ(p.status, 0) << p.out << p.err;
  EXPECT_NE(p.out.find("check        ok: valid, Delaunay"), std::string::npos) << p.out;
  const std::string node = slurp(path("ls.p.node"));
  EXPECT_NE(node.find("# gdmr: this mesh does not meet the requested bounds: GPU memory budget of 4.0 MiB exceeded"),
            std::string::npos);
  EXPECT_GT(header_count(path("ls.p.node")), 436);  // some iterations completed before the budget ran out
  // The same run with room to spare completes.
  const CliRun ok = gdmr("-pq30a1 --backend vulkan --gpu-memory 64 -Q --output " + q(path("ls.2")) + " " +
                         q(kAssets + "/lake_superior.poly"));
  EXPECT_EQ(ok.status, 0) << ok.err;
}

}  // namespace
}  // namespace gdmr
