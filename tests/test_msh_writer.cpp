// gmsh output (io/msh_writer.h) read back with the tests' own MSH reader (msh_test_reader.h): every node with its
// exact coordinates, every triangle with its orientation, every subsegment as a line element, and the physical
// groups (segment markers in 1D, region attributes in 2D) with their names, in both versions 4.1 and 2.2.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "backend_params.h"
#include "core/error.h"
#include "io/msh_writer.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "msh_test_reader.h"
#include "two_regions_poly.h"

namespace gdmr {
namespace {

namespace fs = std::filesystem;
using testing_msh::MshFile;


class MshWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gdmr_msh_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The domain of `poly_text`, refined to -q25 with its regional area bounds on the CPU backend.
  Mesh mesh_of(const std::string& poly_text) {
    std::ofstream(path("in.poly")) << poly_text;
    Pslg p = read_pslg(path("in.poly"));
    std::vector<std::string> warnings;
    validate_pslg(p, warnings);
    InitialTriangulation init = triangulate(p, {});
    RefineOptions opt;
    opt.quality = true;
    opt.min_angle_deg = 25;
    opt.regional_areas = true;
    refine_on("cpu", init.mesh, opt);
    return init.mesh;
  }
  fs::path dir_;
};

// Checks `f` against `m`: nodes, triangles (as rotations of the mesh's), line elements (one per subsegment, on a
// mesh edge of that marker), and the physical tag of every element against its name.
void expect_matches(const MshFile& f, const Mesh& m) {
  ASSERT_EQ(f.error, "");
  ASSERT_EQ(f.nodes.size(), m.num_vertices());
  for (uint32_t v = 0; v < m.num_vertices(); ++v) {
    const auto it = f.nodes.find(long(v) + 1);
    ASSERT_NE(it, f.nodes.end()) << v;
    EXPECT_EQ(it->second[0], m.points[v].x);  // shortest round-trip text: exact
    EXPECT_EQ(it->second[1], m.points[v].y);
    EXPECT_EQ(it->second[2], 0.0);
  }
  // Mesh triangles by their smallest-vertex-first rotation; mesh edges (directed) with their marker.
  std::map<std::array<long, 3>, double> tri_attr;
  std::map<std::pair<long, long>, int> seg_marker;
  uint64_t subsegments = 0;
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    std::array<long, 3> k = {long(m.v(t, 0)) + 1, long(m.v(t, 1)) + 1, long(m.v(t, 2)) + 1};
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
    const uint32_t r = m.tri_region[t];
    tri_attr[k] = r < m.regions.size() ? m.regions[r].attribute : 0.0;
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t e = GDMR_EDGE_REF(t, i);
      if (m.seg(e) == GDMR_NONE) continue;
      // Triangle's edge rule (io/boundary_markers.h): a boundary segment marked 0 carries 1.
      const int marker = m.segments[m.seg(e)].marker;
      seg_marker[{long(m.org(e)) + 1, long(m.dst(e)) + 1}] = marker != 0 ? marker : m.twin(e) == GDMR_NONE ? 1 : 0;
      if (m.twin(e) == GDMR_NONE || e < m.twin(e)) ++subsegments;
    }
  }
  uint64_t lines = 0, triangles = 0;
  std::set<long> tags;
  for (const testing_msh::Element& e : f.elements) {
    EXPECT_TRUE(tags.insert(e.tag).second) << "element tag " << e.tag << " twice";
    const auto name = f.names.find({e.type == 1 ? 1 : 2, e.physical});
    ASSERT_NE(name, f.names.end()) << "element " << e.tag << ": physical tag " << e.physical << " has no name";
    if (e.type == 1) {
      ++lines;
      const auto it = seg_marker.find({e.nodes[0], e.nodes[1]});
      ASSERT_NE(it, seg_marker.end()) << "line " << e.tag << " is no subsegment (as oriented in its triangle)";
      EXPECT_EQ(name->second, "marker_" + std::to_string(it->second)) << e.tag;
    } else {
      ASSERT_EQ(e.type, 2);
      ++triangles;
      std::array<long, 3> k = {e.nodes[0], e.nodes[1], e.nodes[2]};
      std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
      const auto it = tri_attr.find(k);
      ASSERT_NE(it, tri_attr.end()) << "triangle " << e.tag << " is not a mesh triangle, counter-clockwise";
      if (m.regions.empty())
        EXPECT_EQ(name->second, "domain");
      else
        EXPECT_EQ(name->second, "attribute_" + (it->second == 7.5 ? std::string("7.5") : std::to_string(int(it->second))));
    }
  }
  EXPECT_EQ(lines, subsegments);
  EXPECT_EQ(triangles, m.num_triangles());
  EXPECT_EQ(tags.size(), f.elements.size());
  if (!tags.empty()) {
    EXPECT_EQ(*tags.begin(), 1);
    EXPECT_EQ(*tags.rbegin(), long(tags.size()));
  }
}

const std::map<std::pair<int, int>, std::string> kTwoRegionNames = {
    {{1, 1}, "marker_1"}, {{1, 3}, "marker_3"},      {{1, 5}, "marker_5"},       {{1, 6}, "marker_-2"},
    {{2, 1}, "attribute_1"}, {{2, 2}, "attribute_7.5"},  // the boundary segments marked 0 are in marker_1
};

TEST_F(MshWriterTest, Version41RoundTripsWithConsistentEntities) {
  const Mesh m = mesh_of(kTwoRegions);
  write_msh(path("two.msh"), m, MshVersion::k41);
  const MshFile f = testing_msh::read_msh(path("two.msh"));
  EXPECT_EQ(f.version, "4.1");
  EXPECT_EQ(f.names, kTwoRegionNames);
  // One curve per marker and one surface per attribute, each carrying its one physical group.
  EXPECT_EQ(f.entity_physicals.size(), 6u);
  for (const auto& [key, phys] : f.entity_physicals) {
    ASSERT_EQ(phys.size(), 1u);
    EXPECT_TRUE(f.names.count({key.first, phys[0]})) << key.first << " " << key.second;
  }
  expect_matches(f, m);
}

TEST_F(MshWriterTest, Version22RoundTrips) {
  const Mesh m = mesh_of(kTwoRegions);
  write_msh(path("two.msh"), m, MshVersion::k22);
  const MshFile f = testing_msh::read_msh(path("two.msh"));
  EXPECT_EQ(f.version, "2.2");
  EXPECT_EQ(f.names, kTwoRegionNames);
  EXPECT_TRUE(f.entity_physicals.empty());
  expect_matches(f, m);
}

TEST_F(MshWriterTest, WithoutRegionsOneDomainGroup) {
  std::string no_regions = kTwoRegions;
  no_regions = no_regions.substr(0, no_regions.rfind("2\n1 0.5")) + "0\n";
  const Mesh m = mesh_of(no_regions);
  ASSERT_TRUE(m.regions.empty());
  for (MshVersion v : {MshVersion::k41, MshVersion::k22}) {
    write_msh(path("one.msh"), m, v);
    const MshFile f = testing_msh::read_msh(path("one.msh"));
    EXPECT_EQ(f.names.at({2, 1}), "domain");
    EXPECT_EQ(f.names.size(), 5u);  // markers 1, 3, 5, -2 and the domain
    expect_matches(f, m);
  }
}

TEST_F(MshWriterTest, UnwritablePathIsAnInputError) {
  const Mesh m = mesh_of(kTwoRegions);
  EXPECT_THROW(write_msh(path("no/such/dir/x.msh"), m, MshVersion::k41), InputError);
}

}  // namespace
}  // namespace gdmr
