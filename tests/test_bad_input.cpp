// Broken input: every file in tests/data/bad/ must be refused with a message naming the file, the right line and
// the problem; validate_pslg's refusals and repairs on in-memory PSLGs; the broad phase against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "core/error.h"
#include "core/predicates.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

// CPU time of this thread: the machine may be busy with other builds, and wall time would then measure them.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string bad(const std::string& name) { return std::string(GDMR_TEST_DATA_DIR) + "/bad/" + name; }

// The strict validation of --strict-segments: crossing segments are refused (by default they are split, as
// Triangle does; test_messy_input.cpp).
const ValidateOptions kStrict{false};

// Reads (and, when asked, validates strictly) a file; returns the InputError's message, or "" when nothing was
// thrown.
std::string error_of(const std::string& path, bool validate) {
  try {
    Pslg p = read_pslg(path);
    if (validate) {
      std::vector<std::string> w;
      validate_pslg(p, w, kStrict);
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct BadFile {
  const char* file;
  int line;            // 0: the message names the file without a line
  const char* phrase;  // what the message must say about the problem
  bool validate;       // false: the reader alone must refuse it
};

const BadFile kBadFiles[] = {
    {"missing_fields.node", 3, "missing fields: vertex line has 3 fields, expected 4", false},
    {"too_many_fields.node", 4, "too many fields: vertex line has 4 fields, expected 3", false},
    {"not_a_number.node", 4, "vertex 2: x coordinate 'abc' is not a number", false},
    {"trailing_garbage.node", 4, "vertex 3: y coordinate '1.5x' is not a number", false},
    {"out_of_range_number.node", 3, "x coordinate '1e999' is out of range", false},
    {"nan_coordinate.node", 3, "y coordinate 'nan' is not finite", false},
    {"inf_coordinate.node", 4, "x coordinate '-inf' is not finite", false},
    {"negative_count.poly", 5, "segment count -3 is negative", false},
    {"absurd_count.node", 2, "vertex count 1000000000 is impossible", false},
    {"count_not_integer.poly", 5, "segment count '2.5' is not an integer", false},
    {"bad_dimension.node", 1, "dimension is 3", false},
    {"bad_marker_count.node", 1, "boundary marker count is 2: it must be 0 or 1", false},
    {"first_index.node", 2, "first vertex is numbered 2: numbering must start at 0 or 1", false},
    {"nonsequential.node", 4, "vertex numbered 4, expected 3: vertices must be numbered consecutively", false},
    {"premature_eof.node", 10, "expected 12 vertices (declared on line 3), file ends after 7", false},
    {"premature_eof_segments.poly", 7, "expected 3 segments (declared on line 6), file ends after 1", false},
    {"premature_eof_holes.poly", 13, "expected 2 holes (declared on line 12), file ends after 1", false},
    {"premature_eof_regions.poly", 14, "expected 2 regions (declared on line 13), file ends after 1", false},
    {"endpoint_out_of_range.poly", 9, "segment 3: endpoint 5 is out of range (vertices are numbered 1..4)", false},
    {"endpoint_zero_in_1based.poly", 8, "endpoint 0 is out of range (vertices are numbered 1..3)", false},
    {"marker_not_integer.poly", 7, "segment 2: boundary marker '1.5' is not an integer", false},
    {"missing_holes.poly", 8, "file ends before the hole count line", false},
    {"missing_segments.poly", 5, "file ends before the segment count line", false},
    {"too_few_segments.poly", 8, "too many fields: the hole count line has 3 fields", false},
    {"trailing_lines.poly", 11, "unexpected line after the last section", false},
    {"hole_not_number.poly", 10, "hole 1: y coordinate 'y' is not a number", false},
    {"region_short.poly", 11, "missing fields: region line has 3 fields, expected 4 to 5", false},
    {"empty.node", 0, "no data in the file", false},
    {"comments_only.poly", 3, "no data in the file", false},
    {"missing_node_beside.poly", 2, "missing_node_beside.node: cannot open: No such file or directory", false},
    // Well-formed files that validation refuses.
    {"crossing.poly", 9, "segment 2 crosses segment 4 (", true},
    {"overlap.poly", 9, "segment 1 overlaps segment 5 (", true},
    {"zero_length.poly", 9, "segment 4 has zero length: both ends are vertex 2", true},
    {"zero_length_coincident.poly", 10, "segment 4 has zero length: its ends, vertex 2 and vertex 4, are the same point (1, 0)", true},
    {"collinear.node", 0, "all 4 distinct vertices lie on one line", true},
    {"two_vertices.node", 0, "only 2 distinct vertices", true},
    {"no_vertices.node", 0, "the input has no vertices", true},
};

TEST(BadInput, EveryBadFileIsRefusedWithFileLineAndReason) {
  for (const BadFile& b : kBadFiles) {
    const std::string path = bad(b.file);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const std::string msg = error_of(path, b.validate);
    ASSERT_FALSE(msg.empty()) << b.file << " was accepted";
    const std::string head = b.line > 0 ? path + ":" + std::to_string(b.line) + ": " : path + ": ";
    EXPECT_EQ(msg.rfind(head, 0), 0u) << b.file << ": message should start with '" << head << "': " << msg;
    EXPECT_NE(msg.find(b.phrase), std::string::npos) << b.file << ": missing '" << b.phrase << "' in: " << msg;
    // A file the reader refuses must not depend on validation, and one only validation refuses must read.
    if (b.validate) {
      EXPECT_EQ(error_of(path, false), "") << b.file;
    }
  }
  // Every bad file is covered by the table (the two files of the broken .node-beside-.poly pair count once).
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(GDMR_TEST_DATA_DIR) + "/bad")) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, std::size(kBadFiles) + 2) << "a bad file without a test (or a test without its file)";
}

TEST(BadInput, CrossingNamesBothSegmentsAndLines) {
  const std::string f = bad("crossing.poly");
  EXPECT_EQ(error_of(f, true), f + ":9: segment 2 crosses segment 4 (" + f + ":11) at a point interior to both");
  const std::string o = bad("overlap.poly");
  EXPECT_EQ(error_of(o, true),
            o + ":9: segment 1 overlaps segment 5 (" + o + ":13): they are collinear and share more than a point");
}

TEST(BadInput, ErrorInTheNodeBesideAPolyNamesTheNodeFile) {
  const std::string msg = error_of(bad("broken_beside.poly"), false);
  EXPECT_EQ(msg.rfind(bad("broken_beside.node") + ":3: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("'zero' is not a number"), std::string::npos) << msg;
}

TEST(BadInput, MissingFileAndDirectory) {
  const std::string missing = bad("no_such_file.poly");
  EXPECT_EQ(error_of(missing, false), missing + ": cannot open: No such file or directory");
  const std::string dir = std::string(GDMR_TEST_DATA_DIR) + "/bad";
  const std::string msg = error_of(dir, false);
  EXPECT_EQ(msg.rfind(dir + ": cannot ", 0), 0u) << msg;  // "cannot read: Is a directory"
}

// ---- rows of docs/INPUT_ERRORS.md that need the triangulation or the refinement ----------------------------------
// (the other triangulation rows are in tests/test_triangulate_errors.cpp)

std::string triangulate_error(const Pslg& p) {
  try {
    triangulate(p, {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Pslg named_square() {
  Pslg p;
  p.source = "sq.poly";
  p.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  p.point_markers.assign(4, 1);
  p.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
  p.has_segments_section = true;
  p.hole_lines = {{"sq.poly", 14}};
  return p;
}

TEST(BadInput, HoleOnAVertexOrInTheRemovedExterior) {
  Pslg on_vertex = named_square();
  on_vertex.holes = {{{1, 1}}};
  EXPECT_EQ(triangulate_error(on_vertex), "sq.poly:14: hole 1 lies on a vertex");
  // An L: the notch is inside the convex hull but outside the domain.
  Pslg ell = named_square();
  ell.points = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  ell.point_markers.assign(6, 1);
  ell.segments.clear();
  for (uint32_t i = 0; i < 6; ++i) ell.segments.push_back({i, (i + 1) % 6, 1});
  ell.holes = {{{1.5, 1.5}}};
  EXPECT_EQ(triangulate_error(ell), "sq.poly:14: hole 1 lies outside the domain");
}

// Not refused, but the bounds cannot be met: features a few units in the last place of their coordinates wide
// (3e-7 at 1e9). Refinement ends saying so (the CLI then exits 6, tests/test_cli.cpp), and the mesh is sound.
TEST(BadInput, FeaturesBelowDoublePrecisionEndWithPoorTrianglesLeft) {
  Pslg p = named_square();
  const double c = std::cos(0.5), s = std::sin(0.5), k = 3e-7;
  const Vec2 base[] = {{0, 0}, {3, 0}, {3, 2}, {0, 2}, {1, 0.5}, {2, 0.5}, {2, 1.5}, {1, 1.5}};
  p.points.clear();
  for (Vec2 b : base) p.points.push_back({1e9 + k * (c * b.x - s * b.y), 1e9 + k * (s * b.x + c * b.y)});
  p.point_markers.assign(8, 1);
  p.segments.clear();
  for (uint32_t i = 0; i < 4; ++i) {
    p.segments.push_back({i, (i + 1) % 4, 1});
    p.segments.push_back({4 + i, 4 + (i + 1) % 4, 1});
  }
  p.holes = {{{1e9 + k * (c * 1.5 - s * 1.0), 1e9 + k * (s * 1.5 + c * 1.0)}}};
  std::vector<std::string> w;
  validate_pslg(p, w);
  InitialTriangulation init = triangulate(p, {});
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = 30;
  std::unique_ptr<Backend> cpu = make_cpu_backend();
  Refiner refiner(*cpu, init.mesh, o);
  const RefineReport& r = refiner.run();
  EXPECT_EQ(r.stop, StopReason::kConverged);
  EXPECT_GT(r.final.poor, 0u);
  EXPECT_FALSE(meets_bounds(r));
  EXPECT_EQ(r.stop_message, std::to_string(r.final.poor) + " poor triangles left that no insertion can fix");
}

// ---- validate_pslg on in-memory input -------------------------------------------------------------------------

Pslg make(std::vector<Vec2> pts, std::vector<std::pair<uint32_t, uint32_t>> segs) {
  Pslg p;
  p.points = std::move(pts);
  p.point_markers.assign(p.points.size(), 0);
  for (auto [a, b] : segs) p.segments.push_back({a, b, 1});
  p.has_segments_section = true;
  return p;
}

std::string validate_error(Pslg p) {
  std::vector<std::string> w;
  try {
    validate_pslg(p, w, kStrict);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const Vec2 kSquare[] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};

TEST(Validate, InMemoryRefusalsUseInputAndIndex) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(validate_error(make({{0, 0}, {1, nan}, {0, 1}}, {})), "<input>: vertex 1 has a non-finite coordinate (1, nan)");
  EXPECT_NE(validate_error(make({{0, 0}, {1, 0}, {inf, 1}}, {})).find("vertex 2 has a non-finite"), std::string::npos);
  Pslg hole = make({{0, 0}, {1, 0}, {0, 1}}, {});
  hole.holes.push_back({{nan, 0}});
  EXPECT_NE(validate_error(hole).find("hole 0 has a non-finite coordinate"), std::string::npos);
  Pslg region = make({{0, 0}, {1, 0}, {0, 1}}, {});
  region.regions.push_back({{0.1, 0.1}, nan, 1});
  EXPECT_NE(validate_error(region).find("region 0 has a non-finite value"), std::string::npos);
  EXPECT_EQ(validate_error(make({}, {})), "<input>: the input has no vertices");
  EXPECT_EQ(validate_error(make({{0, 0}, {1, 0}, {0, 1}}, {{0, 3}})),
            "<input>: segment 0 has endpoint 3, but there are only 3 vertices");
  EXPECT_EQ(validate_error(make({{0, 0}, {1, 0}, {0, 1}}, {{0, 1}, {2, 2}})),
            "<input>: segment 1 has zero length: both ends are vertex 2");
  EXPECT_EQ(validate_error(make({{0, 0}, {1, 0}, {0, 1}, {1, 0}}, {{1, 3}})),
            "<input>: segment 0 has zero length: its ends, vertex 1 and vertex 3, are the same point (1, 0)");
  EXPECT_NE(validate_error(make({{0, 0}, {1, 1}, {0, 0}, {1, 1}}, {})).find("only 2 distinct vertices"),
            std::string::npos);
  // Collinear by the exact predicate although no two coordinates agree.
  EXPECT_NE(validate_error(make({{0.5, 0.25}, {1.5, 0.75}, {-3, -1.5}, {1e6, 500000}}, {})).find("lie on one line"),
            std::string::npos);
}

TEST(Validate, CrossingAndOverlapNameBothSegments) {
  std::vector<Vec2> pts(std::begin(kSquare), std::end(kSquare));
  EXPECT_EQ(validate_error(make(pts, {{0, 1}, {1, 2}, {0, 2}, {1, 3}})),
            "<input>: segment 2 crosses segment 3 at a point interior to both");
  // Collinear overlap without a shared vertex: (0,0)-(2,0) and (1,0)-(4,0).
  pts.push_back({2, 0});
  pts.push_back({1, 0});
  EXPECT_EQ(validate_error(make(pts, {{0, 4}, {5, 1}})),
            "<input>: segment 0 overlaps segment 1: they are collinear and share more than a point");
  // Overlap along a shared ray: (0,0)-(4,0) and (0,0)-(2,0).
  EXPECT_NE(validate_error(make(pts, {{0, 1}, {0, 4}})).find("segment 0 overlaps segment 1"), std::string::npos);
  // Vertical collinear overlap (the interval test switches to y).
  EXPECT_NE(validate_error(make({{0, 0}, {0, 3}, {0, 1}, {0, 5}, {1, 0}}, {{0, 1}, {2, 3}})).find("overlaps"),
            std::string::npos);
  // Collinear, touching at a shared end only: fine; collinear and disjoint: fine.
  EXPECT_EQ(validate_error(make(pts, {{0, 5}, {5, 4}, {4, 1}})), "");
  EXPECT_EQ(validate_error(make({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 1}}, {{0, 1}, {2, 3}})), "");
}

TEST(Validate, DuplicateVerticesAreRemovedAndArraysStayInStep) {
  Pslg p = make({{0, 0}, {4, 0}, {4, 4}, {4, 0}, {0, 4}, {-0.0, 0}}, {{0, 1}, {3, 2}, {2, 4}, {4, 5}});
  p.point_markers = {1, 2, 3, 4, 5, 6};
  p.num_point_attrs = 1;
  p.point_attrs = {{10}, {20}, {30}, {40}, {50}, {60}};
  p.point_lines = {{"f", 1}, {"f", 2}, {"f", 3}, {"f", 4}, {"f", 5}, {"f", 6}};
  std::vector<std::string> w;
  validate_pslg(p, w);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("f:4: vertex 3 duplicates vertex 1 (f:2) at (4, 0): removed"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("f:6: vertex 5 duplicates vertex 0 (f:1)"), std::string::npos) << w[1];  // -0 == +0
  ASSERT_EQ(p.points.size(), 4u);
  EXPECT_EQ(p.point_markers, (std::vector<int>{1, 2, 3, 5}));
  EXPECT_EQ(p.point_attrs, (std::vector<std::vector<double>>{{10}, {20}, {30}, {50}}));
  ASSERT_EQ(p.point_lines.size(), 4u);
  EXPECT_EQ(p.point_lines[3].line, 5);
  // Segments now use the first occurrences under the new numbering: a closed square 0-1-2-3.
  ASSERT_EQ(p.segments.size(), 4u);
  const uint32_t want[4][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.segments[i].a, want[i][0]) << i;
    EXPECT_EQ(p.segments[i].b, want[i][1]) << i;
  }
}

TEST(Validate, DuplicateSegmentsEitherDirectionAreDropped) {
  Pslg p = make(std::vector<Vec2>(std::begin(kSquare), std::end(kSquare)), {{0, 1}, {1, 2}, {1, 0}, {2, 3}, {0, 1}});
  p.segments[2].marker = 7;
  std::vector<std::string> w;
  validate_pslg(p, w);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "<input>: segment 2 duplicates segment 0: dropped");
  EXPECT_EQ(w[1], "<input>: segment 4 duplicates segment 0: dropped");
  ASSERT_EQ(p.segments.size(), 3u);
  EXPECT_EQ(p.segments[0].marker, 1);  // the first one is kept
  EXPECT_EQ(p.segments[2].a, 2u);
}

TEST(Validate, SegmentThroughVerticesIsSplitInOrder) {
  // The diagonal (4,4)->(0,0) passes through (1,1), (3,3) and (2,2), listed out of order; (1,1+ulp) is off it.
  const double above = std::nextafter(1.0, 2.0);
  Pslg p = make({{0, 0}, {4, 0}, {4, 4}, {3, 3}, {1, 1}, {2, 2}, {1, above}}, {{0, 1}, {2, 0}, {1, 2}});
  p.segments[1].marker = 5;
  p.segment_lines = {{"f", 1}, {"f", 2}, {"f", 3}};
  std::vector<std::string> w;
  validate_pslg(p, w);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NE(w[0].find("f:2: segment 1 passes through vertex 3"), std::string::npos) << w[0];
  ASSERT_EQ(p.segments.size(), 6u);
  const uint32_t chain[4][2] = {{2, 3}, {3, 5}, {5, 4}, {4, 0}};  // from (4,4) down to (0,0)
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.segments[1 + i].a, chain[i][0]) << i;
    EXPECT_EQ(p.segments[1 + i].b, chain[i][1]) << i;
    EXPECT_EQ(p.segments[1 + i].marker, 5);
    EXPECT_EQ(p.segment_lines[1 + i].line, 2);
  }
  EXPECT_EQ(p.segments[0].b, 1u);  // the others keep their place
  EXPECT_EQ(p.segments[5].a, 1u);
  EXPECT_EQ(p.segments[5].b, 2u);
}

TEST(Validate, ExactNearMissesAreNotTouches) {
  // A segment ending one ulp above another's interior neither crosses nor touches it; ending exactly on it is a
  // T-junction (split); a vertex one ulp off a segment is left alone.
  const double up = std::nextafter(1.0, 2.0);
  Pslg miss = make({{0, 0}, {2, 2}, {1, up}, {1, 5}, {3, 0}}, {{0, 1}, {2, 3}});
  std::vector<std::string> w;
  validate_pslg(miss, w);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(miss.segments.size(), 2u);
  Pslg touch = make({{0, 0}, {2, 2}, {1, 1}, {1, 5}, {3, 0}}, {{0, 1}, {2, 3}});
  validate_pslg(touch, w);
  EXPECT_EQ(w.size(), 1u);
  EXPECT_EQ(touch.segments.size(), 3u);
  // One ulp below the vertex, the second segment does cross the first.
  const double down = std::nextafter(1.0, 0.0);
  EXPECT_NE(validate_error(make({{0, 0}, {2, 2}, {1, down}, {1, 5}, {3, 0}}, {{0, 1}, {2, 3}})).find("crosses"),
            std::string::npos);
}

TEST(Validate, CrossingAtAnInputVertexIsSplitNotRefused) {
  // Two diagonals of the square cross at (2,2), where an input vertex sits: both are split there.
  Pslg p = make({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {2, 2}}, {{0, 2}, {1, 3}});
  std::vector<std::string> w;
  validate_pslg(p, w);
  EXPECT_EQ(w.size(), 2u);
  ASSERT_EQ(p.segments.size(), 4u);
  for (const Segment& s : p.segments) EXPECT_TRUE(s.a == 4 || s.b == 4);
}

TEST(Validate, NodeOnlyInputWithoutSegments) {
  Pslg p = make({{0, 0}, {1, 0}, {0, 1}, {1, 0}}, {});
  p.has_segments_section = false;
  std::vector<std::string> w;
  validate_pslg(p, w);
  EXPECT_EQ(w.size(), 1u);
  EXPECT_EQ(p.points.size(), 3u);
}

TEST(Validate, ManyWarningsAreCapped) {
  std::vector<Vec2> pts{{0, 0}, {1, 0}, {0, 1}};
  for (int i = 0; i < 100; ++i) pts.push_back({0, 1});
  Pslg p = make(pts, {});
  std::vector<std::string> w;
  validate_pslg(p, w);
  ASSERT_EQ(w.size(), 11u);
  EXPECT_EQ(w.back(), "90 more duplicate vertices removed (not listed)");
  EXPECT_EQ(p.points.size(), 3u);
}

// ---- the broad phase finds what brute force finds -------------------------------------------------------------

// The smallest pair (s, t) of segments that properly cross, by brute force with the exact predicate.
std::pair<int, int> first_crossing(const Pslg& p) {
  for (size_t s = 0; s < p.segments.size(); ++s)
    for (size_t t = s + 1; t < p.segments.size(); ++t) {
      const Vec2 a = p.points[p.segments[s].a], b = p.points[p.segments[s].b];
      const Vec2 c = p.points[p.segments[t].a], d = p.points[p.segments[t].b];
      if (orient2d(a, b, c) * orient2d(a, b, d) < 0 && orient2d(c, d, a) * orient2d(c, d, b) < 0)
        return {static_cast<int>(s), static_cast<int>(t)};
    }
  return {-1, -1};
}

TEST(Validate, BroadPhaseAgreesWithBruteForce) {
  // Random segments, mostly short with a few long ones (which cross many grid cells), in a wide box so the grid
  // is not square. Random doubles: no collinear or touching cases, only proper crossings or none.
  for (int seed = 0; seed < 40; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(0, 100), uy(0, 10), len(-1.5, 1.5);
    const int n = 60 + seed * 10;
    Pslg p;
    for (int i = 0; i < n; ++i) {
      const Vec2 a{ux(rng), uy(rng)};
      const double scale = i % 17 == 0 ? 20 : 1;
      p.points.push_back(a);
      p.points.push_back({a.x + scale * len(rng), a.y + scale * len(rng)});
      p.segments.push_back({static_cast<uint32_t>(2 * i), static_cast<uint32_t>(2 * i + 1), 0});
    }
    const auto [s, t] = first_crossing(p);
    const std::string msg = validate_error(p);
    if (s < 0) {
      EXPECT_EQ(msg, "") << "seed " << seed;
    } else {
      EXPECT_EQ(msg, "<input>: segment " + std::to_string(s) + " crosses segment " + std::to_string(t) +
                         " at a point interior to both")
          << "seed " << seed;
    }
  }
}

TEST(Validate, VerticesOnLongDiagonalsAreAllFound) {
  // 200 parallel diagonals, each spanning the whole grid, with exact integer points placed on them.
  Pslg p;
  const int lines = 200, len = 400;
  size_t planted = 0;
  for (int i = 0; i < lines; ++i) {
    const uint32_t a = static_cast<uint32_t>(p.points.size());
    p.points.push_back({0, 3.0 * i});
    p.points.push_back({double(len), 3.0 * i + len});
    p.segments.push_back({a, a + 1, 0});
    for (int k = 1 + i % 7; k < len; k += 37) {
      p.points.push_back({double(k), 3.0 * i + k});
      ++planted;
    }
  }
  std::vector<std::string> w;
  validate_pslg(p, w);
  EXPECT_EQ(p.segments.size(), static_cast<size_t>(lines) + planted);
  // Every piece runs up the diagonal direction, from a to b.
  for (const Segment& s : p.segments) {
    const Vec2 a = p.points[s.a], b = p.points[s.b];
    ASSERT_EQ(b.x - a.x, b.y - a.y);
    ASSERT_GT(b.x - a.x, 0);
  }
}

TEST(Validate, HundredThousandSegmentsInWellUnderASecond) {
  // One closed ring of 100k vertices (a finely sampled circle): the shape of a large real input.
  const size_t n = 100000;
  Pslg p;
  for (size_t i = 0; i < n; ++i) {
    const double t = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    p.points.push_back({std::cos(t) * 1000, std::sin(t) * 1000});
    p.segments.push_back({static_cast<uint32_t>(i), static_cast<uint32_t>((i + 1) % n), 1});
  }
  std::vector<std::string> w;
  const double t0 = cpu_seconds();
  validate_pslg(p, w);
  const double s = cpu_seconds() - t0;
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(p.segments.size(), n);
  std::printf("validated %zu segments in %.3f s\n", n, s);
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
  EXPECT_LT(s, 0.5);  // optimised builds only (the sanitizer build runs at -O1, instrumented)
#endif
}

}  // namespace
}  // namespace gdmr
