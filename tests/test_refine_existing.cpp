// Refining an existing mesh (Triangle's -r, triangulate/existing_mesh.h): a mesh gdmr wrote is read back with its
// .poly (and an .area file), refined again on every backend and checked independently: valid, Delaunay, every
// segment covered, the area of the input mesh kept, and the new bounds met. Also the reconstruction on its own
// (segments joined back, Lawson flips of a non-Delaunay input) and the errors for bad .area and .poly files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "backend_params.h"
#include "check/checker.h"
#include "core/error.h"
#include "core/geometry.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "io/triangle_writer.h"
#include "triangulate/existing_mesh.h"
#include "triangulate/segment_chains.h"

namespace gdmr {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    dir_ = fs::temp_directory_path() / ("gdmr_existing_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempDir() { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }

 private:
  fs::path dir_;
};

// key.1: the key asset meshed with -pq20 on the CPU backend and written as Triangle files (with its .poly), as
// `gdmr -pq20 key.poly` would. Returns the domain area of the first run.
struct FirstRun {
  Pslg pslg;
  double area = 0;
  uint32_t triangles = 0;
};
FirstRun write_key_1(const TempDir& dir) {
  FirstRun r;
  r.pslg = read_pslg(std::string(GDMR_ASSETS_DIR) + "/key.poly");
  std::vector<std::string> warnings;
  validate_pslg(r.pslg, warnings);
  InitialTriangulation init = triangulate(r.pslg, {});
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = 20;
  refine_on("cpu", init.mesh, opt);
  write_triangle_files(dir.path("key.1"), init.mesh, r.pslg, TriangleOutputOptions{});
  r.area = init.domain_area;
  r.triangles = init.mesh.num_triangles();
  return r;
}

ExistingMeshFiles key_1_files(const TempDir& dir, bool with_area) {
  return {dir.path("key.1.node"), dir.path("key.1.ele"), dir.path("key.1.poly"), with_area ? dir.path("key.1.area") : ""};
}

// The checks of a converged refinement of an existing mesh: the reconstructed segments covered, the input mesh's
// area kept, Delaunay (conforming: no subsegment is left encroached), and the bounds asked for.
CheckOptions converged(const ExistingMesh& em, double input_area, const RefineOptions& opt) {
  CheckOptions c;
  c.pslg = &em.pslg;
  c.conforming = !(opt.quality && opt.diametral_lenses);  // lenses: constrained Delaunay only
  c.expected_area = input_area;
  if (opt.quality) c.min_angle_deg = opt.min_angle_deg;
  c.max_area = opt.max_area;
  c.regional_areas = opt.regional_areas;
  return c;
}

class RefineExisting : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { GDMR_SKIP_IF_UNAVAILABLE(GetParam()); }
};

TEST_P(RefineExisting, KeyFromQ20RefinedAgainToQ30) {
  TempDir dir;
  const FirstRun first = write_key_1(dir);
  ExistingMesh em = read_existing_mesh(key_1_files(dir, false));
  EXPECT_EQ(em.mesh.num_triangles(), first.triangles);
  EXPECT_EQ(em.flips, 0u);  // gdmr's output is constrained Delaunay already
  EXPECT_TRUE(em.warnings.empty()) << em.warnings.front();
  EXPECT_EQ(em.boundary_edges, 0u);  // every boundary edge is listed in key.1.poly
  // The subsegments are joined back into the input's straight segments (the key has no collinear pair of input
  // segments with one marker, so the count is the same).
  EXPECT_EQ(em.mesh.segments.size(), first.pslg.segments.size());
  EXPECT_EQ(em.pslg.holes.size(), 1u);
  EXPECT_NEAR(em.domain_area, first.area, 1e-12 * first.area);

  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = 30;
  const RefineReport rep = refine_on(GetParam(), em.mesh, opt);
  EXPECT_EQ(rep.stop, StopReason::kConverged) << rep.stop_message;
  EXPECT_GT(em.mesh.num_triangles(), first.triangles);
  const CheckReport chk = check_mesh(em.mesh, converged(em, first.area, opt));
  EXPECT_TRUE(chk.ok) << chk.summary();
  EXPECT_GE(chk.min_angle_deg, 30 - 1e-9);
}

// An .area file whose bounds differ from triangle to triangle (tight, loose, unconstrained): each triangle's
// region carries its bound, refinement meets every one of them, and the unconstrained ones are left to -q.
TEST_P(RefineExisting, PerTriangleAreaBoundsFromAnAreaFile) {
  TempDir dir;
  const FirstRun first = write_key_1(dir);
  const double bounds[4] = {0.02, 0.1, 0, -1};  // 0 and negative: no constraint
  std::string area = std::to_string(first.triangles) + "\n# i area\n";
  for (uint32_t t = 0; t < first.triangles; ++t) area += std::to_string(t + 1) + " " + std::to_string(bounds[t % 4]) + "\n";
  dir.write("key.1.area", area);
  ExistingMesh em = read_existing_mesh(key_1_files(dir, true));
  ASSERT_TRUE(em.area_regions.active);
  EXPECT_EQ(em.mesh.regions.size(), 3u);  // (no attribute, 0.02), (no attribute, 0.1), (no attribute, none)
  for (uint32_t t = 0; t < em.mesh.num_triangles(); ++t) {
    const double b = em.mesh.regions[em.mesh.tri_region[t]].max_area;
    EXPECT_EQ(b, bounds[t % 4] > 0 ? bounds[t % 4] : -1) << "triangle " << t;
  }

  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = 25;
  opt.regional_areas = true;
  const RefineReport rep = refine_on(GetParam(), em.mesh, opt);
  EXPECT_EQ(rep.stop, StopReason::kConverged) << rep.stop_message;
  const CheckReport chk = check_mesh(em.mesh, converged(em, first.area, opt));
  EXPECT_TRUE(chk.ok) << chk.summary();
  // The tight bound really drove refinement somewhere, and unconstrained triangles stayed larger than it.
  uint64_t tight = 0;
  double largest_unconstrained = 0;
  for (uint32_t t = 0; t < em.mesh.num_triangles(); ++t) {
    const Region& r = em.mesh.regions[em.mesh.tri_region[t]];
    const double a = 0.5 * area2(em.mesh.points[em.mesh.v(t, 0)], em.mesh.points[em.mesh.v(t, 1)], em.mesh.points[em.mesh.v(t, 2)]);
    if (r.max_area == 0.02) {
      ++tight;
      EXPECT_LE(a, 0.02 * (1 + 1e-12));
    }
    if (r.max_area <= 0) largest_unconstrained = std::max(largest_unconstrained, a);
  }
  EXPECT_GT(tight, 2u * ((first.triangles + 3) / 4));  // the tight quarter was split, several triangles each
  EXPECT_GT(largest_unconstrained, 2 * 0.02);  // the tight bound is not applied globally

  // The files show the attribute table (none here), and the refinement's table comes back for the checker.
  show_attribute_regions(em.mesh, em.area_regions);
  EXPECT_TRUE(em.mesh.regions.empty());
  for (uint32_t r : em.mesh.tri_region) ASSERT_EQ(r, GDMR_NONE);
  restore_area_regions(em.mesh, em.area_regions);
  EXPECT_EQ(em.mesh.regions.size(), 3u);
  EXPECT_TRUE(check_mesh(em.mesh, converged(em, first.area, opt)).ok);
}

INSTANTIATE_TEST_SUITE_P(Backends, RefineExisting, ::testing::ValuesIn(test_backends()), backend_param_name);

// A kite split along its long diagonal, which is not Delaunay: -r must flip it before refining. Listed in a .poly,
// the same diagonal is a segment and stays.
const char* kKiteNode = "4 2 0 0\n1 -2 0\n2 0 -1\n3 2 0\n4 0 1\n";
const char* kKiteEle = "2 3 0\n1 1 2 3\n2 1 3 4\n";

TEST(ExistingMesh, NonDelaunayInputIsFlippedFirst) {
  TempDir dir;
  dir.write("kite.node", kKiteNode);
  dir.write("kite.ele", kKiteEle);
  ExistingMesh em = read_existing_mesh({dir.path("kite.node"), dir.path("kite.ele"), "", ""});
  EXPECT_EQ(em.flips, 1u);
  EXPECT_EQ(em.boundary_edges, 4u);
  EXPECT_EQ(em.mesh.segments.size(), 4u);
  CheckOptions c;
  c.pslg = &em.pslg;
  c.expected_area = 4;
  const CheckReport chk = check_mesh(em.mesh, c);
  EXPECT_TRUE(chk.ok) << chk.summary();

  dir.write("kite.poly", "0 2 0 1\n1 1\n1 1 3 7\n0\n");
  em = read_existing_mesh({dir.path("kite.node"), dir.path("kite.ele"), dir.path("kite.poly"), ""});
  EXPECT_EQ(em.flips, 0u);
  EXPECT_EQ(em.listed_edges, 1u);
  ASSERT_EQ(em.mesh.segments.size(), 5u);
  EXPECT_EQ(em.mesh.segments[0].marker, 7);
  EXPECT_TRUE(check_mesh(em.mesh, c).ok);
}

// Collinear subsegments with one marker become one segment whose inner vertices are Steiner points on it; a corner
// or a change of marker ends a segment.
TEST(ExistingMesh, SubsegmentsJoinIntoStraightSegments) {
  // The square 0..2 with a vertex in the middle of each side; the left side's two halves have different markers.
  const std::vector<Vec2> p = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  std::vector<Subsegment> subs;
  for (uint32_t i = 0; i < 8; ++i) subs.push_back({i, (i + 1) % 8, i == 7 ? 3 : 1, {}});
  const JoinedSegments j = join_subsegments(p, subs);
  ASSERT_EQ(j.segments.size(), 5u);  // bottom, right, top, and the left side in two pieces
  for (uint32_t v : {0u, 2u, 4u, 6u, 7u}) EXPECT_EQ(j.vert_kind[v], GDMR_VERT_INPUT) << v;
  for (uint32_t v : {1u, 3u, 5u}) {
    ASSERT_LT(j.vert_kind[v], j.segments.size()) << v;
    const Segment& s = j.segments[j.vert_kind[v]];
    EXPECT_TRUE((s.a == v - 1 && s.b == v + 1) || (s.a == v + 1 && s.b == v - 1)) << v;
  }
  for (size_t i = 0; i < subs.size(); ++i) EXPECT_EQ(j.segments[j.segment_of[i]].marker, subs[i].marker);

}

// A polyline that bends so gently that every vertex is straight within rounding locally, but 1e-6 off the line
// between its ends: it is cut into pieces that are each straight to the checker's tolerance.
TEST(ExistingMesh, GentlyCurvingChainIsCutIntoStraightPieces) {
  const int n = 100;
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) p.push_back({double(i), 5e-10 * i * (n - i)});
  std::vector<Subsegment> subs;
  for (uint32_t i = 0; i < n; ++i) subs.push_back({i, i + 1, 1, {}});
  const JoinedSegments j = join_subsegments(p, subs);
  EXPECT_GT(j.segments.size(), 1u);
  EXPECT_LT(j.segments.size(), 60u);  // pieces of a few subsegments each, not one per subsegment
  for (uint32_t v = 0; v <= n; ++v) {
    if (j.vert_kind[v] == GDMR_VERT_INPUT) continue;
    ASSERT_LT(j.vert_kind[v], j.segments.size()) << v;
    const Segment& s = j.segments[j.vert_kind[v]];
    const Vec2 a = p[s.a], b = p[s.b];
    const double len = std::sqrt(dist2(a, b));
    EXPECT_LE(std::fabs(cross(b - a, p[v] - a)) / len, 1e-9 * len) << v;
  }
}

// Every bad side file names its file and line.
struct BadCase {
  const char* name;
  const char* file;     // "area" or "poly"
  const char* text;
  const char* message;  // expected after "<path>:"
};

class ExistingMeshErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ExistingMeshErrors, NameFileAndLine) {
  const BadCase& c = GetParam();
  TempDir dir;
  dir.write("kite.node", kKiteNode);
  dir.write("kite.ele", kKiteEle);
  const std::string side = dir.path(std::string("kite.") + c.file);
  dir.write(std::string("kite.") + c.file, c.text);
  ExistingMeshFiles f{dir.path("kite.node"), dir.path("kite.ele"), "", ""};
  (std::string(c.file) == "area" ? f.area : f.poly) = side;
  try {
    read_existing_mesh(f);
    FAIL() << c.name << ": no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(side + ":" + c.message, 0), 0u) << c.name << ": " << e.what();
  }
}

const BadCase kBadCases[] = {
    {"area_count", "area", "3\n1 0.5\n2 0.5\n3 0.5\n", "1: the .area lists 3 triangles, the mesh has 2"},
    {"area_not_number", "area", "2\n1 0.5\n2 big\n", "3: bad area 'big'"},
    {"area_nan", "area", "2\n1 nan\n2 1\n", "2: bad area 'nan'"},
    {"area_missing", "area", "2\n1 0.5\n2\n", "3: missing area"},
    {"area_index", "area", "2\n1 0.5\n3 0.5\n", "3: triangle numbered 3, expected 2"},
    {"area_extra_field", "area", "2\n1 0.5 7\n2 0.5\n", "2: an area line is \"i area\", found 3 fields"},
    {"area_short", "area", "2\n1 0.5\n", "2: unexpected end of file, expected an area line (\"i area\")"},
    {"area_trailing", "area", "2\n1 0.5\n2 0.5\n3 0.5\n", "4: more lines than the 2 triangles the header announces"},
    {"poly_not_an_edge", "poly", "0 2 0 1\n1 1\n# the short diagonal is no edge\n1 2 4 1\n0\n",
     "4: segment 1 (vertices 2, 4) is not an edge of the mesh (" /* path follows */},
    {"poly_self_segment", "poly", "0 2 0 1\n1 1\n1 3 3 1\n0\n", "3: segment 1 (vertices 3, 3) has both ends at the same vertex"},
    {"poly_vertex_count", "poly", "2 2 0 0\n1 -2 0\n2 0 -1\n0 0\n0\n", "2: the .poly lists 2 vertices, the mesh ("},
    {"poly_vertices_differ", "poly", "4 2 0 0\n1 -2 0\n2 0 -1\n3 2 0.5\n4 0 1\n0 0\n0\n",
     "4: vertex 3 is not at the mesh's vertex 3 ("},
};

INSTANTIATE_TEST_SUITE_P(Files, ExistingMeshErrors, ::testing::ValuesIn(kBadCases),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

// A segment listed twice and a hole inside the mesh are warnings: the repeat and the hole are dropped.
TEST(ExistingMesh, RepeatedSegmentAndHoleInsideAreDroppedWithWarnings) {
  TempDir dir;
  dir.write("kite.node", kKiteNode);
  dir.write("kite.ele", kKiteEle);
  dir.write("kite.poly", "0 2 0 1\n2 1\n1 1 2 4\n2 2 1 4\n2\n1 0.1 0.1\n2 9 9\n");
  const ExistingMesh em = read_existing_mesh({dir.path("kite.node"), dir.path("kite.ele"), dir.path("kite.poly"), ""});
  ASSERT_EQ(em.warnings.size(), 2u);
  EXPECT_EQ(em.warnings[0], dir.path("kite.poly") + ":4: segment 2 (vertices 2, 1) is listed twice; the repeat is ignored");
  EXPECT_EQ(em.warnings[1],
            dir.path("kite.poly") + ":6: hole 1 lies inside the mesh; ignored (refining with -r carves no holes)");
  EXPECT_EQ(em.listed_edges, 1u);
  EXPECT_EQ(em.mesh.segments[0].marker, 4);  // the listed marker wins over the boundary's 1
  ASSERT_EQ(em.pslg.holes.size(), 1u);       // the hole outside is kept for the output .poly
  EXPECT_EQ(em.pslg.holes[0].p.x, 9);
}

TEST(ExistingMesh, InvertedTriangleIsRefused) {
  TempDir dir;
  dir.write("kite.node", kKiteNode);
  dir.write("kite.ele", "3 3 0\n1 1 2 3\n2 1 3 4\n3 2 4 3\n");  // the third overlaps, clockwise
  try {
    read_existing_mesh({dir.path("kite.node"), dir.path("kite.ele"), "", ""});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kite.ele: triangle 3 (vertices 2, 4, 3) is inverted"), std::string::npos)
        << e.what();
  }
  // A flat triangle: a fifth vertex on the kite's bottom-right side, used as a corner of a sliver.
  dir.write("flat.node", "5 2 0 0\n1 -2 0\n2 0 -1\n3 2 0\n4 0 1\n5 1 -0.5\n");
  dir.write("flat.ele", "3 3 0\n1 1 2 3\n2 1 3 4\n3 2 5 3\n");
  try {
    read_existing_mesh({dir.path("flat.node"), dir.path("flat.ele"), "", ""});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flat.ele: triangle 3 (vertices 2, 5, 3) is degenerate"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gdmr
