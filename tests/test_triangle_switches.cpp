// The Triangle switches scripts pass, on real runs of the gdmr program: -j, -I, -O, -X accepted and doing what
// Triangle documents; -o2's six-node triangles in Triangle's node order; the switches gdmr does not do refused
// with one clear line; Ctrl-C ending a run with status 130 and no files.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "triangle_compat_fixture.h"

namespace gdmr {
namespace {

class SwitchesTest : public CompatTest {};  // one suite per file (the fixture header is per translation unit)

// A unit square with a square hole and one vertex inside the hole (which no triangle uses).
constexpr const char* kHolePoly = R"(9 2 0 0
1 0 0
2 1 0
3 1 1
4 0 1
5 0.3 0.3
6 0.7 0.3
7 0.7 0.7
8 0.3 0.7
9 0.5 0.5
8 0
1 1 2
2 2 3
3 3 4
4 4 1
5 5 6
6 6 7
7 7 8
8 8 5
1
1 0.45 0.45
)";

double ele_area(const std::vector<std::vector<std::string>>& node, const std::vector<std::vector<std::string>>& ele) {
  std::map<long, std::pair<double, double>> at;
  for (size_t i = 1; i < node.size(); ++i) at[std::stol(node[i][0])] = {num(node[i][1]), num(node[i][2])};
  double total = 0;
  for (size_t i = 1; i < ele.size(); ++i) {
    const auto a = at.at(std::stol(ele[i][1])), b = at.at(std::stol(ele[i][2])), c = at.at(std::stol(ele[i][3]));
    total += 0.5 * ((b.first - a.first) * (c.second - a.second) - (b.second - a.second) * (c.first - a.first));
  }
  return total;
}

TEST_F(SwitchesTest, DashJLeavesUnusedVerticesOut) {
  write("h.poly", kHolePoly);
  ASSERT_EQ(gdmr("-pq30 -Q --output " + q("all") + " " + q("h.poly")).status, 0);
  ASSERT_EQ(gdmr("-pq30j -Q --output " + q("j") + " " + q("h.poly")).status, 0);
  const auto all = records("all.node"), j = records("j.node"), ele = records("j.ele");
  EXPECT_EQ(std::stoul(j[0][0]), std::stoul(all[0][0]) - 1);  // the vertex in the hole is gone
  std::set<long> used;
  for (size_t i = 1; i < ele.size(); ++i)
    for (int k = 1; k <= 3; ++k) used.insert(std::stol(ele[i][k]));
  EXPECT_EQ(used.size(), j.size() - 1);  // every vertex written is used, numbered 1..n
  EXPECT_EQ(*used.begin(), 1);
  EXPECT_EQ(*used.rbegin(), static_cast<long>(j.size() - 1));
  EXPECT_NEAR(ele_area(j, ele), 1 - 0.16, 1e-12);  // and the renumbered triangles still cover the domain
}

TEST_F(SwitchesTest, DashONeglectsHoles) {
  write("h.poly", kHolePoly);
  ASSERT_EQ(gdmr("-pO -Q --output " + q("o") + " " + q("h.poly")).status, 0);
  EXPECT_NEAR(ele_area(records("o.node"), records("o.ele")), 1.0, 1e-12);
}

TEST_F(SwitchesTest, DashIWritesWithoutIterationNumberButNeverOverAnInput) {
  write("h.poly", kHolePoly);
  CliResult r = gdmr("-pqI -Q " + q("h.poly"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("would overwrite an input file"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = gdmr("-pqIP -Q " + q("h.poly"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(path("h.node")));
  EXPECT_TRUE(fs::exists(path("h.ele")));
  EXPECT_FALSE(fs::exists(path("h.1.node")));
}

TEST_F(SwitchesTest, DashXIsAcceptedSilently) {
  write("h.poly", kHolePoly);
  const CliResult r = gdmr("-pqX --output " + q("x") + " " + q("h.poly"));
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
}

TEST_F(SwitchesTest, UnsupportedSwitchesAreRefusedWithOneClearLine) {
  write("h.poly", kHolePoly);
  for (const std::string s : {"u", "v", "g", "s", "w", "W", "L"}) {
    const CliResult r = gdmr("-pq" + s + " " + q("h.poly"));
    EXPECT_EQ(r.status, 2) << s;
    EXPECT_EQ(r.err.rfind("gdmr: -", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("-" + s), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not supported"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(path("h.1.node")));
  }
  const CliResult r = gdmr("-po3 " + q("h.poly"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("-o2"), std::string::npos) << r.err;
}

TEST_F(SwitchesTest, SecondOrderElementsUseTrianglesNodeOrder) {
  write("h.poly", kHolePoly);
  ASSERT_EQ(gdmr("-pq30a0.01o2e -Q --output " + q("s") + " " + q("h.poly")).status, 0);
  const auto node = records("s.node"), ele = records("s.ele"), edge = records("s.edge");
  ASSERT_EQ(ele[0][1], "6");
  std::map<long, std::pair<double, double>> at;
  for (size_t i = 1; i < node.size(); ++i) at[std::stol(node[i][0])] = {num(node[i][1]), num(node[i][2])};
  // One midpoint node per edge, numbered after the vertices.
  const size_t vertices = node.size() - 1 - std::stoul(edge[0][0]);
  std::set<long> mids;
  for (size_t i = 1; i < ele.size(); ++i) {
    ASSERT_EQ(ele[i].size(), 7u);
    for (int j = 0; j < 3; ++j) {
      // Node 4 + j lies at the midpoint of the edge opposite corner j, i.e. between corners j+1 and j+2.
      const auto b = at.at(std::stol(ele[i][1 + (j + 1) % 3])), c = at.at(std::stol(ele[i][1 + (j + 2) % 3]));
      const long mid = std::stol(ele[i][4 + j]);
      EXPECT_GT(mid, static_cast<long>(vertices));
      EXPECT_EQ(at.at(mid).first, 0.5 * (b.first + c.first)) << "triangle " << ele[i][0] << " node " << 4 + j;
      EXPECT_EQ(at.at(mid).second, 0.5 * (b.second + c.second)) << "triangle " << ele[i][0] << " node " << 4 + j;
      mids.insert(mid);
    }
  }
  EXPECT_EQ(mids.size(), std::stoul(edge[0][0]));  // shared by the two triangles of an interior edge
  // Midpoints on the boundary carry the boundary marker 1, interior ones 0.
  size_t boundary = 0;
  for (long m : mids) boundary += node[m][3] == "1";
  size_t boundary_edges = 0;
  for (size_t i = 1; i < edge.size(); ++i) boundary_edges += edge[i][3] == "1";
  EXPECT_EQ(boundary, boundary_edges);
}

TEST_F(SwitchesTest, CtrlCStopsWithStatus130AndNoFiles) {
  // Long enough on the cpu backend (millions of triangles) that the interrupt after 1.5 s lands mid-refinement.
  // --foreground: one SIGINT to gdmr alone, as a terminal's Ctrl-C sends it (without it timeout signals its whole
  // process group as well, a second SIGINT that, by design, ends the program at once).
  const CliResult r = gdmr("-pq30a0.00005 --output " + q("big") + " --stats " + q("big.json") + " '" +
                         std::string(GDMR_ASSETS_DIR) + "/lake_superior.poly'",
                     "timeout --foreground --preserve-status -s INT 1.5 ");
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("gdmr: interrupted"), std::string::npos) << r.err;
  for (const char* f : {"big.node", "big.ele", "big.poly", "big.json"}) EXPECT_FALSE(fs::exists(path(f))) << f;
}

}  // namespace
}  // namespace gdmr
