// The gmsh (.msh 4.1 and 2.2) and VTK (.vtu) files gdmr writes, read back by meshio, the Python library most FEM
// pipelines load meshes with: point, triangle and line-element counts, a few coordinates to the last bit, the
// first triangle, the physical groups and their names, and the VTU cell fields. The files come from the gdmr
// program itself and the reference is the .node/.ele/.poly it wrote in the same run.
// Skips when no python3 with meshio is found (GDMR_PYTHON, python3 on PATH, /usr/bin/python3 are tried; CI
// installs python3-meshio through scripts/install-deps.sh).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "file_records.h"
#include "io/mesh_reader.h"
#include "two_regions_poly.h"

namespace gdmr {
namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The first interpreter that can import meshio, or "".
std::string python_with_meshio() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("GDMR_PYTHON")) candidates.push_back(env);
  candidates.push_back("python3");
  candidates.push_back("/usr/bin/python3");
  for (const std::string& py : candidates)
    if (run("'" + py + "' -c 'import meshio' >/dev/null 2>&1") == 0) return py;
  return "";
}

// Prints "<file> <key> <values...>" lines for every file given; the C++ side compares them with the mesh.
const char* kScript = R"(import sys, meshio
for path in sys.argv[1:]:
    name = path.rsplit("/", 1)[-1]
    m = meshio.read(path)
    def say(*words): print(name, *words)
    say("points", len(m.points))
    for i in (0, 1, len(m.points) - 1):
        say("point", i, repr(float(m.points[i][0])), repr(float(m.points[i][1])), repr(float(m.points[i][2])))
    for kind in ("line", "triangle", "line3", "triangle6"):
        blocks = [k for k, c in enumerate(m.cells) if c.type == kind]
        say(kind + "s", sum(len(m.cells[k].data) for k in blocks))
        if blocks:
            say("first_" + kind, *[int(v) for v in m.cells[blocks[0]].data[0]])
        if "gmsh:physical" in m.cell_data:
            tags = set()
            for k in blocks:
                tags.update(int(t) for t in m.cell_data["gmsh:physical"][k])
            say("physical_" + kind, *sorted(tags))
    for group, (tag, dim) in sorted(m.field_data.items()):
        say("group", group, int(tag), int(dim))
    for field in ("area", "region", "quality", "min_angle"):
        if field in m.cell_data:
            values = [float(v) for block in m.cell_data[field] for v in block]
            say("field", field, len(values), repr(sum(values)), repr(min(values)), repr(max(values)))
)";

class MeshioRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    python_ = python_with_meshio();
    if (python_.empty()) GTEST_SKIP() << "no python3 with meshio (apt-get install python3-meshio)";
    dir_ = fs::temp_directory_path() / ("gdmr_meshio_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Runs the script on the files; returns "file key" -> the values of that line.
  std::map<std::string, std::vector<std::string>> meshio_facts(const std::vector<std::string>& files) {
    std::ofstream(path("facts.py")) << kScript;
    std::string cmd = "'" + python_ + "' '" + path("facts.py") + "'";
    for (const std::string& f : files) cmd += " '" + path(f) + "'";
    cmd += " >'" + path("facts.txt") + "' 2>'" + path("facts.err") + "'";
    EXPECT_EQ(run(cmd), 0) << testing_files::slurp(path("facts.err"));
    std::map<std::string, std::vector<std::string>> facts;
    for (const auto& r : testing_files::records(path("facts.txt"))) {
      if (r.size() < 2) continue;
      std::string key = r[0] + " " + r[1];
      size_t first_value = 2;
      if (r[1] == "point" || r[1] == "group" || r[1] == "field") key += " " + r[2], first_value = 3;
      facts[key] = std::vector<std::string>(r.begin() + first_value, r.end());
    }
    return facts;
  }

  std::string python_;
  fs::path dir_;
};


double real(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

TEST_F(MeshioRoundTrip, MshBothVersionsAndVtuReadBackByMeshio) {
  std::ofstream(path("two.poly")) << kTwoRegions;
  const std::string cmd = "'" + std::string(GDMR_CLI_PATH) + "' -pq25aA -Q --backend cpu --output '" + path("two.1") +
                          "' --msh '" + path("two.msh") + "' --msh22 '" + path("two22.msh") + "' --vtu '" +
                          path("two.vtu") + "' '" + path("two.poly") + "'";
  ASSERT_EQ(run(cmd), 0);
  TriangleMeshFileInfo info;
  const Mesh m = read_triangle_mesh(path("two.1.node"), path("two.1.ele"), &info);
  const auto poly = testing_files::records(path("two.1.poly"));
  const long subsegments = std::stol(poly[1][0]);
  // The first triangle of the lowest attribute (1): the msh files list triangles by physical group.
  uint32_t first_of_group = 0;
  while (info.triangle_attrs[first_of_group] != 1) ++first_of_group;

  const auto facts = meshio_facts({"two.msh", "two22.msh", "two.vtu"});
  for (const std::string f : {"two.msh", "two22.msh", "two.vtu"}) {
    SCOPED_TRACE(f);
    const bool msh = f != "two.vtu";
    ASSERT_TRUE(facts.count(f + " points")) << "meshio printed nothing for " << f;
    EXPECT_EQ(std::stoul(facts.at(f + " points")[0]), m.num_vertices());
    EXPECT_EQ(std::stoul(facts.at(f + " triangles")[0]), m.num_triangles());
    EXPECT_EQ(std::stol(facts.at(f + " lines")[0]), msh ? subsegments : 0);
    for (uint32_t v : {0u, 1u, m.num_vertices() - 1}) {
      const auto& p = facts.at(f + " point " + std::to_string(v));
      EXPECT_EQ(real(p[0]), m.points[v].x) << v;
      EXPECT_EQ(real(p[1]), m.points[v].y) << v;
      EXPECT_EQ(real(p[2]), 0.0) << v;
    }
    const uint32_t t = msh ? first_of_group : 0;
    const auto& tri = facts.at(f + " first_triangle");
    ASSERT_EQ(tri.size(), 3u);
    for (uint32_t i = 0; i < 3; ++i) EXPECT_EQ(std::stoul(tri[i]), m.v(t, i)) << "corner " << i;  // meshio is 0-based
    if (msh) {
      // Triangle's edge rule: the boundary segments marked 0 carry 1 (io/boundary_markers.h).
      EXPECT_EQ(facts.at(f + " physical_line"), (std::vector<std::string>{"1", "3", "5", "6"}));
      EXPECT_EQ(facts.at(f + " physical_triangle"), (std::vector<std::string>{"1", "2"}));
      const std::map<std::string, std::vector<std::string>> groups = {
          {"marker_1", {"1", "1"}}, {"marker_3", {"3", "1"}},    {"marker_5", {"5", "1"}},        {"marker_-2", {"6", "1"}},
          {"attribute_1", {"1", "2"}}, {"attribute_7.5", {"2", "2"}},
      };
      for (const auto& [name, tag_dim] : groups) EXPECT_EQ(facts.at(f + " group " + name), tag_dim) << name;
      EXPECT_FALSE(facts.count(f + " group marker_0"));
    } else {
      const auto& area = facts.at(f + " field area");
      EXPECT_EQ(std::stoul(area[0]), m.num_triangles());
      EXPECT_NEAR(real(area[1]), 2.0, 1e-12);     // the domain's area
      EXPECT_GT(real(area[2]), 0.0);              // every triangle counter-clockwise
      EXPECT_LE(real(area[3]), 0.05 * (1 + 1e-12));  // the larger regional bound
      const auto& region = facts.at(f + " field region");
      EXPECT_EQ(real(region[2]), 1.0);  // the regions' attributes (as the .ele's -A column), none outside them
      EXPECT_EQ(real(region[3]), 7.5);
      const auto& angle = facts.at(f + " field min_angle");
      EXPECT_GE(real(angle[2]), 25 - 1e-9);
    }
  }
}

// -o2: six-node triangles and three-node boundary lines in the MSH files, quadratic triangles (VTK type 22) in
// the binary VTU; every node the .node lists (vertices, then midpoints), in the same numbering.
TEST_F(MeshioRoundTrip, SecondOrderMshAndVtuReadBackByMeshio) {
  std::ofstream(path("two.poly")) << kTwoRegions;
  const std::string cmd = "'" + std::string(GDMR_CLI_PATH) + "' -pq25aAo2 -Q --backend cpu --output '" +
                          path("two.1") + "' --msh '" + path("two.msh") + "' --msh22 '" + path("two22.msh") +
                          "' --vtu '" + path("two.vtu") + "' '" + path("two.poly") + "'";
  ASSERT_EQ(run(cmd), 0);
  const auto node = testing_files::records(path("two.1.node"));
  const auto ele = testing_files::records(path("two.1.ele"));
  const auto poly = testing_files::records(path("two.1.poly"));
  const unsigned long nodes = std::stoul(node[0][0]), triangles = std::stoul(ele[0][0]);
  ASSERT_EQ(ele[0][1], "6");
  const auto facts = meshio_facts({"two.msh", "two22.msh", "two.vtu"});
  for (const std::string f : {"two.msh", "two22.msh", "two.vtu"}) {
    SCOPED_TRACE(f);
    const bool msh = f != "two.vtu";
    ASSERT_TRUE(facts.count(f + " points"));
    EXPECT_EQ(std::stoul(facts.at(f + " points")[0]), nodes);
    EXPECT_EQ(std::stoul(facts.at(f + " triangle6s")[0]), triangles);
    EXPECT_EQ(std::stoul(facts.at(f + " triangles")[0]), 0u);
    EXPECT_EQ(std::stol(facts.at(f + " line3s")[0]), msh ? std::stol(poly[1][0]) : 0);
    // The last node is a midpoint: the .node's coordinates, bit for bit.
    const auto& p = facts.at(f + " point " + std::to_string(nodes - 1));
    EXPECT_EQ(real(p[0]), real(node.back()[1]));
    EXPECT_EQ(real(p[1]), real(node.back()[2]));
    if (!msh) continue;
    // gmsh's order (corners, then the midpoints of edges 01, 12, 20) against Triangle's in the .ele (corners,
    // then the midpoints opposite corners 0, 1, 2), for the first six-node triangle of the first group.
    const auto& t6 = facts.at(f + " first_triangle6");
    ASSERT_EQ(t6.size(), 6u);
    bool found = false;
    for (size_t r = 1; r < ele.size() && !found; ++r) {
      if (ele[r].size() < 7 || std::stoul(ele[r][1]) - 1 != std::stoul(t6[0]) ||
          std::stoul(ele[r][2]) - 1 != std::stoul(t6[1]))
        continue;
      found = true;
      EXPECT_EQ(std::stoul(ele[r][6]) - 1, std::stoul(t6[3]));  // edge 01 is opposite corner 2
      EXPECT_EQ(std::stoul(ele[r][4]) - 1, std::stoul(t6[4]));  // edge 12 is opposite corner 0
      EXPECT_EQ(std::stoul(ele[r][5]) - 1, std::stoul(t6[5]));  // edge 20 is opposite corner 1
    }
    EXPECT_TRUE(found);
  }
}

}  // namespace
}  // namespace gdmr
